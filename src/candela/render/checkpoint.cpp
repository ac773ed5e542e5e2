#include "candela/render/checkpoint.h"

#include <bit>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "candela/core/error.h"

namespace candela::render {

static_assert(std::endian::native == std::endian::little,
              "the checkpoint format is little-endian; a big-endian host needs byte swaps here");

namespace {

constexpr uint64_t kFnvOffset = 0xcbf29ce484222325ull;
constexpr uint64_t kFnvPrime = 0x100000001b3ull;
constexpr uint64_t kMaxIdentity = 1 << 20;
constexpr int kMaxSide = 32768;

uint64_t fnv1a(const void* data, size_t n, uint64_t h = kFnvOffset) {
    const auto* p = static_cast<const uint8_t*>(data);
    for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * kFnvPrime;
    return h;
}

// The frame's channels, in file order: a four-byte tag, floats per pixel.
struct Channel {
    char tag[5];
    int floats;
};
constexpr Channel kChannels[] = {{"SUM ", 3}, {"WGHT", 1}, {"RGB ", 3}, {"DPTH", 1},
                                 {"NRML", 3}, {"ALBD", 3}, {"SPP ", 1}};

// The frame's storage of channel i, as floats (count in pixels).
template <class F, class Fn>
void visit_channel(F& f, int i, const Fn& fn) {
    switch (i) {
        case 0:
            fn(f.sum);
            break;
        case 1:
            fn(f.weight);
            break;
        case 2:
            fn(f.film.rgb);
            break;
        case 3:
            fn(f.film.depth);
            break;
        case 4:
            fn(f.film.normal);
            break;
        case 5:
            fn(f.film.albedo);
            break;
        default:
            fn(f.film.spp);
            break;
    }
}

class Writer {
public:
    template <class T>
    void pod(const T& v) {
        raw(&v, sizeof v);
    }
    void raw(const void* p, size_t n) {
        const auto* b = static_cast<const uint8_t*>(p);
        out.insert(out.end(), b, b + n);
    }
    std::vector<uint8_t> out;
};

class Reader {
public:
    Reader(const std::vector<uint8_t>& bytes, const std::string& name) : b_(bytes), name_(name) {}

    [[noreturn]] void fail(size_t at, const std::string& what) const {
        throw Error(name_ + ": byte " + std::to_string(at) + ": " + what);
    }
    // n bytes of `what`, or an error naming where the file ends.
    const uint8_t* take(size_t n, const std::string& what) {
        if (n > b_.size() - pos_)
            fail(pos_, "the file ends inside " + what + " (" + std::to_string(n) +
                           " bytes expected, " + std::to_string(b_.size() - pos_) +
                           " left): a truncated checkpoint");
        const uint8_t* p = b_.data() + pos_;
        pos_ += n;
        return p;
    }
    template <class T>
    T pod(const std::string& what) {
        T v;
        std::memcpy(&v, take(sizeof v, what), sizeof v);
        return v;
    }
    size_t pos() const { return pos_; }
    size_t size() const { return b_.size(); }
    const uint8_t* data() const { return b_.data(); }

private:
    const std::vector<uint8_t>& b_;
    const std::string& name_;
    size_t pos_ = 0;
};

// "key=value" lines into pairs, in order.
std::vector<std::pair<std::string, std::string>> lines_of(const std::string& identity) {
    std::vector<std::pair<std::string, std::string>> out;
    std::istringstream in(identity);
    std::string line;
    while (std::getline(in, line)) {
        const size_t eq = line.find('=');
        if (eq == std::string::npos)
            out.emplace_back(line, "");
        else
            out.emplace_back(line.substr(0, eq), line.substr(eq + 1));
    }
    return out;
}

class Digest {
public:
    void bytes(const void* p, size_t n) { h_ = fnv1a(p, n, h_); }
    template <class T>
    void pod(const T& v) {
        bytes(&v, sizeof v);
    }
    template <class T>
    void vec(const std::vector<T>& v) {
        pod(uint64_t(v.size()));
        if (!v.empty()) bytes(v.data(), v.size() * sizeof(T));
    }
    void str(const std::string& s) {
        pod(uint64_t(s.size()));
        bytes(s.data(), s.size());
    }
    uint64_t value() const { return h_; }

private:
    uint64_t h_ = kFnvOffset;
};

std::string fmt(float v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", double(v));
    return buf;
}

}  // namespace

std::string scene_digest(const scene::Scene& s, const std::string& extra) {
    static_assert(sizeof(Vec3f) == 12 && sizeof(Vec2f) == 8 && sizeof(Mat4) == 64,
                  "the digest hashes these as plain floats");
    Digest d;
    d.str(extra);
    // Field by field (never a struct's bytes: padding is not data).
    const scene::Camera& c = s.camera;
    d.pod(int(c.projection));
    for (Vec3f v : {c.position, c.look_at, c.up}) d.pod(v);
    for (float v : {c.fov_y_deg, c.ortho_height, c.aspect, c.z_near, c.z_far}) d.pod(v);
    for (const scene::Light& l : s.lights) {
        d.pod(int(l.type));
        for (Vec3f v : {l.position, l.direction, l.ambient, l.diffuse, l.specular, l.spot_direction,
                        l.u, l.v, l.emission})
            d.pod(v);
        for (float v : {l.kc, l.kl, l.kq, l.spot_cutoff_deg, l.spot_exponent}) d.pod(v);
        d.pod(int(l.two_sided));
        d.pod(l.shape);
    }
    for (const scene::Material& m : s.materials) {
        for (Vec3f v : {m.ka, m.kd, m.ks, m.ke, m.kr, m.kt, m.base_color, m.eta, m.k}) d.pod(v);
        for (float v : {m.shininess, m.alpha, m.ior, m.gloss, m.metallic, m.roughness, m.anisotropy,
                        m.transmission, m.normal_scale})
            d.pod(v);
        for (int v : {int(m.model), m.illum, int(m.fresnel), int(m.two_sided), m.back,
                      int(m.cull_back_faces), int(m.emission_two_sided), m.diffuse_texture,
                      m.base_color_texture, m.metallic_roughness_texture, m.normal_texture,
                      m.emissive_texture, m.transmission_texture, m.measured_brdf})
            d.pod(v);
    }
    for (const scene::Texture& t : s.textures) {
        d.pod(t.width);
        d.pod(t.height);
        d.vec(t.rgba);
    }
    for (const scene::MeasuredBrdf& b : s.measured_brdfs) d.vec(b.raw);
    for (const scene::Mesh& m : s.meshes) {
        d.vec(m.positions);
        d.vec(m.normals);
        d.vec(m.uvs);
        d.vec(m.indices);
    }
    for (const scene::Shape& sh : s.shapes) {
        d.pod(int(sh.type));
        d.pod(sh.world_from_object);
        for (int v : {sh.material, sh.mesh, int(sh.quadric)}) d.pod(v);
        for (Vec3f v : {sh.center, sh.u, sh.v, sh.box_min, sh.box_max, sh.radii, sh.normal})
            d.pod(v);
        for (float v : {sh.radius, sh.height, sh.waist, sh.inner_radius}) d.pod(v);
        d.vec(sh.points);
    }
    d.pod(s.background);
    d.pod(s.global_ambient);
    d.pod(s.environment.texture);
    d.pod(s.environment.intensity);
    d.pod(s.environment.rotation_deg);
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016" PRIx64, d.value());
    return hex;
}

std::string render_identity(const std::string& method, const scene::Scene& scene,
                            const Settings& settings, const std::string& scene_digest) {
    const scene::RenderSettings r = resolve(scene, settings);
    const scene::PathSettings& p = r.path;
    const scene::PhotonSettings& ph = r.photon;
    std::string s;
    auto add = [&](const char* key, const std::string& value) {
        s += key;
        s += '=';
        s += value;
        s += '\n';
    };
    add("method", method);
    add("scene", scene_digest);
    add("width", std::to_string(r.width));
    add("height", std::to_string(r.height));
    add("spp", std::to_string(r.spp));
    add("seed", std::to_string(r.seed));
    add("sampler", p.sampler == scene::SamplerKind::kSobol ? "sobol" : "independent");
    add("filter", std::to_string(int(p.filter)) + ":" + fmt(p.filter_radius));
    add("path",
        "depth " + std::to_string(p.max_depth) + ", roulette " + std::to_string(p.roulette_depth));
    add("photon", std::to_string(ph.photons) + ", caustic " + std::to_string(ph.caustic_photons) +
                      ", k " + std::to_string(ph.k) + ", gather " + std::to_string(ph.gather_rays) +
                      ", depth " + std::to_string(ph.max_depth));
    add("accel", settings.accel ? std::to_string(int(*settings.accel)) : "default");
    add("aov", std::to_string(int(settings.aov)));
    return s;
}

std::vector<uint8_t> encode_checkpoint(const std::string& identity, const film::Frame& frame) {
    Writer w;
    w.raw(kCheckpointMagic, sizeof kCheckpointMagic);
    w.pod(kCheckpointVersion);
    w.pod(uint64_t(identity.size()));
    w.raw(identity.data(), identity.size());
    w.pod(int32_t(frame.width));
    w.pod(int32_t(frame.height));
    w.pod(int32_t(frame.samples));
    w.pod(uint32_t(std::size(kChannels)));
    for (int i = 0; i < int(std::size(kChannels)); ++i) {
        w.raw(kChannels[i].tag, 4);
        w.pod(uint32_t(kChannels[i].floats));
        visit_channel(frame, i, [&](const auto& v) {
            w.pod(uint64_t(v.size()));
            if (!v.empty()) w.raw(v.data(), v.size() * sizeof(v[0]));
        });
    }
    const uint64_t sum = fnv1a(w.out.data(), w.out.size());
    w.pod(sum);
    return std::move(w.out);
}

Checkpoint decode_checkpoint(const std::vector<uint8_t>& bytes, const std::string& name) {
    Reader r(bytes, name);
    const uint8_t* magic = r.take(sizeof kCheckpointMagic, "the magic \"CNDLCKPT\"");
    if (std::memcmp(magic, kCheckpointMagic, sizeof kCheckpointMagic) != 0)
        r.fail(0, "not a Candela checkpoint (expected the magic \"CNDLCKPT\")");
    const size_t at_version = r.pos();
    const uint32_t version = r.pod<uint32_t>("the version");
    if (version != kCheckpointVersion)
        r.fail(at_version, "checkpoint version " + std::to_string(version) + ", expected " +
                               std::to_string(kCheckpointVersion));
    Checkpoint c;
    const size_t at_identity = r.pos();
    const uint64_t n_identity = r.pod<uint64_t>("the identity's length");
    if (n_identity > kMaxIdentity)
        r.fail(at_identity, "an identity of " + std::to_string(n_identity) + " bytes (at most " +
                                std::to_string(kMaxIdentity) + " expected)");
    const uint8_t* id = r.take(size_t(n_identity), "the identity");
    c.identity.assign(reinterpret_cast<const char*>(id), size_t(n_identity));
    film::Frame& f = c.frame;
    const size_t at_size = r.pos();
    const int32_t w = r.pod<int32_t>("the width");
    const int32_t h = r.pod<int32_t>("the height");
    if (w < 1 || h < 1 || w > kMaxSide || h > kMaxSide)
        r.fail(at_size, "a frame of " + std::to_string(w) + "x" + std::to_string(h) +
                            " (width and height in [1, 32768] expected)");
    const size_t at_samples = r.pos();
    const int32_t samples = r.pod<int32_t>("the sample count");
    if (samples < 0)
        r.fail(at_samples, "a sample count of " + std::to_string(samples) + " (≥ 0 expected)");
    f.reset(w, h);
    f.samples = samples;
    const size_t n = size_t(w) * size_t(h);
    const size_t at_channels = r.pos();
    const uint32_t channels = r.pod<uint32_t>("the channel count");
    if (channels != std::size(kChannels))
        r.fail(at_channels, std::to_string(channels) + " channels (" +
                                std::to_string(std::size(kChannels)) + " expected)");
    for (int i = 0; i < int(std::size(kChannels)); ++i) {
        const Channel& ch = kChannels[i];
        const std::string what = std::string("channel \"") + ch.tag + "\"";
        const size_t at_tag = r.pos();
        const uint8_t* tag = r.take(4, "the tag of " + what);
        if (std::memcmp(tag, ch.tag, 4) != 0) r.fail(at_tag, "expected the tag of " + what);
        const size_t at_floats = r.pos();
        const uint32_t floats = r.pod<uint32_t>("the floats per pixel of " + what);
        if (floats != uint32_t(ch.floats))
            r.fail(at_floats, what + ": " + std::to_string(floats) + " floats per pixel (" +
                                  std::to_string(ch.floats) + " expected)");
        const size_t at_count = r.pos();
        const uint64_t count = r.pod<uint64_t>("the pixel count of " + what);
        if (count != 0 && count != n)
            r.fail(at_count, what + ": " + std::to_string(count) + " pixels (0 or " +
                                 std::to_string(w) + "x" + std::to_string(h) + " = " +
                                 std::to_string(n) + " expected)");
        const size_t bytes_n = size_t(count) * size_t(floats) * sizeof(float);
        const uint8_t* data = r.take(bytes_n, "the pixels of " + what);
        visit_channel(f, i, [&](auto& v) {
            v.resize(size_t(count));
            if (count) std::memcpy(v.data(), data, bytes_n);
        });
    }
    if (f.sum.size() != f.weight.size())
        r.fail(at_channels, "the sums and weights have different sizes");
    const size_t at_sum = r.pos();
    const uint64_t stored = r.pod<uint64_t>("the checksum");
    if (stored != fnv1a(r.data(), at_sum))
        r.fail(at_sum, "the checksum does not match the contents: the checkpoint is damaged");
    if (r.pos() != r.size())
        r.fail(r.pos(), std::to_string(r.size() - r.pos()) +
                            " bytes after the checksum (the end of the file expected)");
    return c;
}

void check_identity(const std::string& saved, const std::string& wanted, const std::string& name) {
    const auto a = lines_of(saved), b = lines_of(wanted);
    for (const auto& [key, value] : b) {
        std::string have;
        bool found = false;
        for (const auto& [k, v] : a)
            if (k == key) {
                have = v;
                found = true;
            }
        if (!found)
            throw Error(name + ": the checkpoint does not record \"" + key +
                        "\": it is not of this render");
        if (have != value) {
            const std::string what =
                key == "scene"
                    ? "a scene whose data differ (digest " + have + ", this scene's " + value + ")"
                    : key + "=" + have + ", this render asks for " + key + "=" + value;
            throw Error(name + ": the checkpoint is of " + what +
                        "; it resumes only the render "
                        "that wrote it (the same scene, method, settings and seed)");
        }
    }
    if (a.size() != b.size())
        throw Error(name + ": the checkpoint records other settings than this render's");
}

}  // namespace candela::render
