#include "candela/dist/frames.h"

#include <chrono>
#include <cstring>
#include <string>

#include "candela/core/error.h"
#include "candela/core/progress.h"

namespace candela::dist {

namespace {

template <class V>
size_t channel_bytes(const V& v) {
    return sizeof(uint64_t) + v.size() * sizeof(typename V::value_type);
}

template <class V>
uint8_t* put_channel(uint8_t* out, const V& v) {
    const uint64_t n = v.size();
    std::memcpy(out, &n, sizeof n);
    const size_t bytes = size_t(n) * sizeof(typename V::value_type);
    if (bytes) std::memcpy(out + sizeof n, v.data(), bytes);
    return out + sizeof n + bytes;
}

template <class V>
void get_channel(const std::vector<uint8_t>& in, size_t& at, V& v, size_t pixels) {
    uint64_t n = 0;
    if (at + sizeof n > in.size()) throw Error("a distributed frame's bytes end inside a channel");
    std::memcpy(&n, in.data() + at, sizeof n);
    at += sizeof n;
    const size_t bytes = size_t(n) * sizeof(typename V::value_type);
    if ((n != 0 && n != pixels) || at + bytes > in.size())
        throw Error("a distributed frame's channel of " + std::to_string(n) +
                    " pixels does not fit its image of " + std::to_string(pixels));
    v.resize(size_t(n));
    if (bytes) std::memcpy(reinterpret_cast<uint8_t*>(v.data()), in.data() + at, bytes);
    at += bytes;
}

}  // namespace

std::vector<uint8_t> encode_film(const film::Film& film) {
    const int32_t size[2] = {film.width, film.height};
    std::vector<uint8_t> out(sizeof size + channel_bytes(film.rgb) + channel_bytes(film.depth) +
                             channel_bytes(film.normal) + channel_bytes(film.albedo) +
                             channel_bytes(film.spp));
    std::memcpy(out.data(), size, sizeof size);
    uint8_t* p = out.data() + sizeof size;
    p = put_channel(p, film.rgb);
    p = put_channel(p, film.depth);
    p = put_channel(p, film.normal);
    p = put_channel(p, film.albedo);
    put_channel(p, film.spp);
    return out;
}

film::Film decode_film(const std::vector<uint8_t>& in) {
    int32_t size[2] = {0, 0};
    if (in.size() < sizeof size) throw Error("a distributed frame's bytes end inside its size");
    std::memcpy(size, in.data(), sizeof size);
    if (size[0] < 0 || size[1] < 0 || size[0] > 65536 || size[1] > 65536)
        throw Error("a distributed frame of " + std::to_string(size[0]) + "x" +
                    std::to_string(size[1]) + " pixels");
    film::Film film;
    film.width = size[0];
    film.height = size[1];
    const size_t pixels = size_t(film.width) * size_t(film.height);
    size_t at = sizeof size;
    get_channel(in, at, film.rgb, pixels);
    get_channel(in, at, film.depth, pixels);
    get_channel(in, at, film.normal, pixels);
    get_channel(in, at, film.albedo, pixels);
    get_channel(in, at, film.spp, pixels);
    if (at != in.size()) throw Error("a distributed frame's bytes go on after its channels");
    return film;
}

double render_frames(render::Team& team, int count, const std::function<film::Film(int)>& render,
                     const std::function<void(int, film::Film)>& deliver) {
    using Clock = std::chrono::steady_clock;
    const int ranks = team.size(), rank = team.rank();
    double waiting = 0;
    auto timed = [&](const auto& call) {
        const auto t0 = Clock::now();
        call();
        waiting += std::chrono::duration<double>(Clock::now() - t0).count();
    };
    if (rank != 0) {
        for (int i = rank; i < count; i += ranks) {
            if (cancelled()) {
                timed([&] { team.send(0, {}); });  // no more from this rank: an empty message
                break;
            }
            std::vector<uint8_t> image = encode_film(render(i));
            timed([&] { team.send(0, std::move(image)); });
        }
        timed([&] { team.finish_sends(); });
        return waiting;
    }
    std::vector<bool> stopped(size_t(ranks), false);
    for (int i = 0; i < count; ++i) {
        const int owner = i % ranks;
        if (stopped[size_t(owner)]) continue;
        if (owner == 0) {
            if (cancelled()) {
                stopped[0] = true;
                continue;
            }
            deliver(i, render(i));
            continue;
        }
        std::vector<uint8_t> bytes;
        timed([&] { bytes = team.receive(owner); });
        if (bytes.empty()) {
            stopped[size_t(owner)] = true;
            continue;
        }
        deliver(i, decode_film(bytes));
    }
    timed([&] { team.finish_sends(); });
    return waiting;
}

}  // namespace candela::dist
