// The hostile inputs of issue 21's audit, end to end through the `candela` command line: each
// ends with exit 2 and a clear message in under 2 s within 2 GB, or with a correct render, where
// it crashed, looped forever, took gigabytes or echoed 200 MB before. Each run's CPU time (user +
// system: what the run itself costs, whatever else the machine is doing) and peak memory come from
// wait4(); a run that does not end is killed (and fails) after 60 s of wall time.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "candela/io/image.h"
#include "support/file_fixture.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

// Under 2 s and 2 GiB as the audit asks; sanitizer builds run several times slower and bigger.
constexpr double kMaxSeconds = kSanitized ? 20.0 : 2.0;
constexpr long kMaxRssKiB = kSanitized ? 4L << 20 : 2L << 20;

struct CliRun {
    int status = -1;         // the exit status; -1 if killed by a signal or by the timeout
    std::string output;      // stdout and stderr together
    double seconds = 0;      // wall time
    double cpu_seconds = 0;  // user + system time
    long max_rss_kib = 0;
    bool timed_out = false;
};

// Runs the CLI with `args` (no shell), its output into a file, and waits at most `timeout_s`.
CliRun run_cli(const std::vector<std::string>& args, const fs::path& dir, double timeout_s = 60) {
    CliRun r;
    const std::string log = (dir / "cli-output.txt").string();
    std::vector<std::string> argv_s = {CANDELA_CLI_PATH};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    const auto start = std::chrono::steady_clock::now();
    const pid_t pid = fork();
    if (pid == 0) {
        const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd >= 0) {
            dup2(fd, 1);
            dup2(fd, 2);
            close(fd);
        }
        if (!kSanitized) {
            // A safety net, not the test: a regression that allocates without bound fails
            // with bad_alloc at 4 GiB instead of taking the machine's memory.
            rlimit lim{rlim_t(4) << 30, rlim_t(4) << 30};
            setrlimit(RLIMIT_DATA, &lim);
        }
        execv(argv[0], argv.data());
        _exit(127);
    }
    if (pid < 0) return r;
    int st = 0;
    rusage ru{};
    for (;;) {
        const pid_t w = wait4(pid, &st, WNOHANG, &ru);
        if (w == pid) break;
        if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >
            timeout_s) {
            kill(pid, SIGKILL);
            wait4(pid, &st, 0, &ru);
            r.timed_out = true;
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    r.cpu_seconds = double(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                    1e-6 * double(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
    r.max_rss_kib = ru.ru_maxrss;  // kilobytes on Linux
    r.status = !r.timed_out && WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    std::ifstream in(log, std::ios::binary);
    r.output.assign(std::istreambuf_iterator<char>(in), {});
    return r;
}

std::string describe(const CliRun& r) {
    return "exit " + std::to_string(r.status) + (r.timed_out ? " (timed out)" : "") + " in " +
           std::to_string(r.cpu_seconds) + " s of CPU (" + std::to_string(r.seconds) +
           " s wall), " + std::to_string(r.max_rss_kib / 1024) + " MiB; output:\n" +
           r.output.substr(0, 2000);
}

class HostileInput : public candela::testing::FileFixture {
protected:
    // Renders `input` (a scene or model file) and expects exit 2 with every one of `needles`
    // in the message, within the time and memory budget, and no image written.
    void expect_refused(const std::string& input, const std::vector<std::string>& needles,
                        const std::vector<std::string>& extra = {}) {
        const std::string out = (dir_ / "out.png").string();
        std::vector<std::string> args = {"render", input,   "-o",        out,
                                         "--res",  "16x16", "--threads", "1"};
        args.insert(args.end(), extra.begin(), extra.end());
        const CliRun r = run_cli(args, dir_);
        EXPECT_EQ(r.status, 2) << describe(r);
        EXPECT_NE(r.output.find("candela: error: "), std::string::npos) << describe(r);
        for (const std::string& n : needles)
            EXPECT_NE(r.output.find(n), std::string::npos)
                << "want \"" << n << "\"; " << describe(r);
        EXPECT_FALSE(r.timed_out) << describe(r);
        EXPECT_LT(r.cpu_seconds, kMaxSeconds) << describe(r);
        EXPECT_LT(r.max_rss_kib, kMaxRssKiB) << describe(r);
        EXPECT_LT(r.output.size(), 2000u) << describe(r);
        EXPECT_FALSE(fs::exists(out));
    }

    std::string scene(const std::string& name, const std::string& body) {
        last_text_ = "{\"version\": 1, \"render\": {\"width\": 16, \"height\": 16},\n" + body + "}";
        return write(name, last_text_);
    }
    // "name:line:col: " of the first `token` in the last scene() text.
    std::string at(const std::string& name, const std::string& token) const {
        const size_t off = last_text_.find(token);
        int line = 1, col = 1;
        for (size_t i = 0; i < off && i < last_text_.size(); ++i) {
            if (last_text_[i] == '\n') {
                ++line;
                col = 1;
            } else {
                ++col;
            }
        }
        return name + ":" + std::to_string(line) + ":" + std::to_string(col) + ": ";
    }

    std::string last_text_;
};

std::string shared_asset(const std::string& rel) {
    for (const char* base :
         {CANDELA_SOURCE_DIR "/assets/", CANDELA_SOURCE_DIR "/../shared/assets/"}) {
        const fs::path p = fs::path(base) / rel;
        if (fs::is_regular_file(p)) return p.string();
    }
    return "";
}

std::string read_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

// 1. BoxTextured.glb with bufferViews[3] (its PNG) at byteOffset 2^30: tinygltf decoded the image
// from there during LoadBinaryFromFile, before any check (a segfault, exit 139).
TEST_F(HostileInput, GlbImageViewPastItsBuffer) {
    const std::string glb = shared_asset("gltf/BoxTextured/glTF-Binary/BoxTextured.glb");
    if (glb.empty()) GTEST_SKIP() << "BoxTextured.glb not found";
    const std::string bytes = read_bytes(glb);
    uint32_t json_len;
    std::memcpy(&json_len, bytes.data() + 12, 4);
    json doc = json::parse(bytes.substr(20, json_len));
    doc["bufferViews"][3]["byteOffset"] = uint64_t(1) << 30;
    std::string text = doc.dump();
    while (text.size() % 4) text += ' ';
    const std::string bin = bytes.substr(20 + json_len);
    auto u32 = [](uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
    const std::string patched = std::string("glTF", 4) + u32(2) +
                                u32(uint32_t(20 + text.size() + bin.size())) +
                                u32(uint32_t(text.size())) + u32(0x4E4F534A) + text + bin;
    expect_refused(write("crafted.glb", patched),
                   {"crafted.glb: material 0: image 0: buffer view 3 (offset 1073741824, length "
                    "4333) runs past the end of buffer 0 (5176 bytes)"});
}

// 2. A truncated Radiance .hdr as the environment map and as a texture: stb_image read
// zero-length runs from the end of the file forever (CVE-2021-42715).
TEST_F(HostileInput, TruncatedHdrEndsWithAnError) {
    const std::string hdr = shared_asset("hdri/studio_small_03_1k.hdr");
    if (hdr.empty()) GTEST_SKIP() << "studio_small_03_1k.hdr not found";
    const std::string bytes = read_bytes(hdr);
    write("cut.hdr", bytes.substr(0, bytes.size() / 3));
    const std::string env = scene("env.json",
                                  "\"environment\": {\"map\": \"cut.hdr\"}, \"shapes\": "
                                  "[{\"type\": \"sphere\"}]");
    expect_refused(env,
                   {at("env.json", "\"cut.hdr\"") + "environment.map: cannot read environment map",
                    "Radiance HDR: scanline ", "the file ends early (truncated)"},
                   {"-m", "path", "--spp", "1"});
    expect_refused(scene("tex.json",
                         "\"materials\": [{\"name\": \"m\", \"diffuse_texture\": "
                         "\"cut.hdr\"}],\n \"shapes\": [{\"type\": \"sphere\", "
                         "\"material\": \"m\"}]"),
                   {"materials[0].diffuse_texture: cannot read texture", "truncated"});
    // The whole file renders.
    fs::copy_file(hdr, dir_ / "whole.hdr");
    const CliRun ok =
        run_cli({"render",
                 scene("whole.json",
                       "\"environment\": {\"map\": \"whole.hdr\"}, "
                       "\"shapes\": [{\"type\": \"sphere\"}]"),
                 "-m", "path", "--spp", "1", "--threads", "1", "-o", (dir_ / "whole.png").string()},
                dir_);
    EXPECT_EQ(ok.status, 0) << describe(ok);
}

// 3. 40,000 identical faces (a 320 KB OBJ) took 72 s in the vertex normals; so did a fan of
// 40,000 triangles about one vertex. Both render in well under a second now.
TEST_F(HostileInput, FortyThousandFacesAtOneVertexRenderQuickly) {
    std::string same = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    for (int i = 0; i < 40000; ++i) same += "f 1 2 3\n";
    std::string fan = "v 0 0 1\n";
    for (int i = 0; i < 40000; ++i) {
        const double a = 2 * 3.14159265358979 * i / 40000;
        fan += "v " + std::to_string(std::cos(a)) + " " + std::to_string(std::sin(a)) + " 0\n";
    }
    for (int i = 0; i < 40000; ++i)
        fan += "f 1 " + std::to_string(2 + i) + " " + std::to_string(2 + (i + 1) % 40000) + "\n";
    for (const auto& [name, text] : {std::pair{"same.obj", same}, std::pair{"fan.obj", fan}}) {
        const std::string obj = write(name, text);
        const std::string out = (dir_ / (std::string(name) + ".png")).string();
        const CliRun r = run_cli(
            {"render", obj, "-m", "phong", "--res", "32x32", "--threads", "1", "-o", out}, dir_);
        EXPECT_EQ(r.status, 0) << name << ": " << describe(r);
        EXPECT_LT(r.cpu_seconds, 5.0) << name << ": " << describe(r);  // ~0.2 s; loose for CI
        EXPECT_TRUE(fs::exists(out)) << name;
    }
}

// 4. Invalid JSON around a number that overflows a double: the reader's re-scan of the invalid
// text threw past every catch (std::terminate for a library caller; the CLI said "line 1,
// column 1").
TEST_F(HostileInput, OverflowingNumberInInvalidJson) {
    expect_refused(write("a.json", "{\"a\":1e400,}"),
                   {"a.json:1:6: a must be a finite number, got 1e400 (it overflows)"});
    expect_refused(write("b.json", "{\"version\": 1,\n \"camera\": {\"fov\": 1e400"),
                   {"b.json:2:20: camera.fov must be a finite number"});
    expect_refused(write("c.json", "{\"version\": 1, \"render\": {},}"),
                   {"c.json:1:29: JSON syntax error"});
}

// 5. Finite as a double, infinite as the float it is stored in: the light rendered +Inf pixels,
// the radius was accepted, the camera refused for the wrong reason.
TEST_F(HostileInput, NumbersThatOverflowAFloat) {
    const std::string msg =
        "must be a number of magnitude at most 3.4e38 (a 32-bit float), got 1e308";
    const std::string light =
        scene("light.json", "\"lights\": [{\"type\": \"point\", \"intensity\": 1e308}]");
    expect_refused(light, {at("light.json", "1e308") + "lights[0].intensity " + msg});
    const std::string radius =
        scene("radius.json", "\"shapes\": [{\"type\": \"sphere\", \"radius\": 1e308}]");
    expect_refused(radius, {at("radius.json", "1e308") + "shapes[0].radius " + msg});
    const std::string camera = scene("camera.json", "\"camera\": {\"position\": [0, 0, 1e308]}");
    expect_refused(camera, {at("camera.json", "1e308") + "camera.position[2] " + msg});
}

// 6. A 20 MB value in the wrong place is quoted in part (the audit's 200 MB value was echoed in
// full).
TEST_F(HostileInput, HugeValuesAreQuotedInPart) {
    const std::string big(20 << 20, 'x');
    expect_refused(scene("method.json", "\"camera\": {\"fov\": \"" + big + "\"}"),
                   {"camera.fov must be a number, got \"xxxx", "... (20971520 bytes)\""});
    expect_refused(scene("key.json", "\"" + big + "\": 1"),
                   {"unknown key \"xxxx", "(20971520 bytes)\" in the top level"});
}

// 7. A texture that is /dev/zero or a folder was "not found".
TEST_F(HostileInput, TexturesThatAreNotRegularFiles) {
    fs::create_directories(dir_ / "folder.png");
    const std::string shapes = ",\n \"shapes\": [{\"type\": \"sphere\", \"material\": \"m\"}]";
    expect_refused(scene("dir.json",
                         "\"materials\": [{\"name\": \"m\", \"diffuse_texture\": "
                         "\"folder.png\"}]" +
                             shapes),
                   {"folder.png\" is not a regular file (a directory)"});
    if (fs::exists("/dev/zero")) {
        expect_refused(scene("zero.json",
                             "\"materials\": [{\"name\": \"m\", \"diffuse_texture\": "
                             "\"/dev/zero\"}]" +
                                 shapes),
                       {"texture file \"/dev/zero\" is not a regular file (a character device)"});
    }
}

// 8. Tiny TGAs with huge headers: 25 bytes asked for one 6.3 GB allocation; 34 bytes (run-length
// encoded) took 5.8 GB and 24 s, then rendered. Both are refused from the header.
TEST_F(HostileInput, TinyImagesWithHugeHeaders) {
    auto tga = [](int type, int w, int h) {
        std::string b(18, '\0');
        b[2] = char(type);
        b[12] = char(w & 255), b[13] = char(w >> 8), b[14] = char(h & 255), b[15] = char(h >> 8);
        b[16] = 24;
        return b;
    };
    write("flat.tga", tga(2, 20000, 19700) + std::string(7, '\x7f'));
    std::string rle = tga(10, 19000, 19000);
    for (int i = 0; i < 4; ++i) rle += std::string("\xff\x10\x20\x30", 4);
    write("rle.tga", rle);
    ASSERT_EQ(fs::file_size(dir_ / "flat.tga"), 25u);
    ASSERT_EQ(fs::file_size(dir_ / "rle.tga"), 34u);
    const std::string limit = std::to_string(candela::io::max_image_pixels());
    for (const auto& [file, size] :
         {std::pair{"flat.tga", "20000 x 19700"}, std::pair{"rle.tga", "19000 x 19000"}}) {
        expect_refused(
            scene(std::string(file) + ".json",
                  "\"materials\": [{\"name\": \"m\", \"diffuse_texture\": \"" + std::string(file) +
                      "\"}],\n \"shapes\": [{\"type\": \"sphere\", \"material\": \"m\"}]"),
            {std::string(file) + "\": " + "image of " + size + " pixels",
             "is larger than the limit of " + limit + " pixels", "CANDELA_MAX_IMAGE_PIXELS"});
    }
}

// 9. Two findings of the fuzz targets (docs/fuzzing.md) as textures: F6, a 408-byte JPEG on which
// stb_image read past its Huffman table, and F5, a 119-byte EXR header whose attribute size made
// OpenEXR allocate 1.6 GB. libjpeg-turbo and the header check refuse them.
TEST_F(HostileInput, FuzzedJpegAndExrTextures) {
    const std::string regressions = CANDELA_SOURCE_DIR "/tests/fuzz/regressions/image/";
    fs::copy_file(regressions + "crash-8ae5a99575943c92a3a8c59167fc771e422fcb58", dir_ / "f6.jpg");
    fs::copy_file(regressions + "issue21-f5-exr-attribute-size.exr", dir_ / "f5.exr");
    for (const auto& [file, needle] :
         {std::pair{"f6.jpg", "f6.jpg\": cannot read JPEG (at byte 175): Bogus Huffman table"},
          std::pair{"f5.exr", "f5.exr\": cannot read EXR: attribute \"\\x80\" (at byte 8, type "
                              "\"n\") declares 1668481024 bytes, but 103 are left"}}) {
        expect_refused(scene(std::string(file) + ".json",
                             "\"materials\": [{\"name\": \"m\", \"diffuse_texture\": \"" +
                                 std::string(file) +
                                 "\"}],\n \"shapes\": [{\"type\": \"sphere\", \"material\": \"m\"}]"),
                       {needle});
    }
}

}  // namespace
