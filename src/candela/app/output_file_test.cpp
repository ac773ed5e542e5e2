// Output files (app/output_file.h): prepared before the work with the real cause of a refusal,
// replaced atomically keeping the old file's mode, and failures reported with the rename's own
// error.
#include "candela/app/output_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>

#include "candela/core/error.h"
#include "support/file_fixture.h"

namespace candela::app {
namespace {

namespace fs = std::filesystem;
using OutputFile = testing::FileFixture;

std::string message_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

mode_t mode_of(const fs::path& p) {
    struct stat st {};
    ::stat(p.c_str(), &st);
    return st.st_mode & 07777;
}

TEST_F(OutputFile, MissingFoldersAreMadeAndAFolderIsNotAFile) {
    const fs::path deep = dir_ / "a" / "b" / "c.png";
    prepare_output(deep, false, "image");
    EXPECT_TRUE(fs::is_directory(dir_ / "a" / "b"));
    EXPECT_NE(message_of([&] { prepare_output(dir_, false, "image"); }).find(": is a folder"),
              std::string::npos);
    const std::string file = write("f", "x");
    EXPECT_NE(message_of([&] {
                  prepare_output(fs::path(file) / "x.png", false, "image");
              }).find("is not a folder"),
              std::string::npos);
}

TEST_F(OutputFile, AReadOnlyFileIsRefusedUnlessForced) {
    const std::string file = write("ro.png", "old");
    ::chmod(file.c_str(), 0444);
    EXPECT_NE(message_of([&] { prepare_output(file, false, "image"); }).find("read-only"),
              std::string::npos);
    EXPECT_NO_THROW(prepare_output(file, true, "image"));
    write_atomically(file, [](const std::string& tmp) { std::ofstream(tmp) << "new"; });
    std::ifstream in(file);
    std::string text;
    in >> text;
    EXPECT_EQ(text, "new");
    EXPECT_EQ(mode_of(file), 0444u);  // replaced, its mode kept
}

TEST_F(OutputFile, ReplacingKeepsTheMode) {
    const std::string file = write("m.png", "old");
    ::chmod(file.c_str(), 0640);
    write_atomically(file, [](const std::string& tmp) { std::ofstream(tmp) << "new"; });
    EXPECT_EQ(mode_of(file), 0640u);
    EXPECT_FALSE(fs::exists(file + ".partial.png"));
}

// The rename's error is the one reported ("cannot write: Success" was remove()'s errno), and the
// partial file is gone.
TEST_F(OutputFile, ARenameThatFailsNamesItsCause) {
    const fs::path folder = dir_ / "full";
    fs::create_directories(folder / "inside");
    const std::string m = message_of([&] {
        write_atomically(folder, [](const std::string& tmp) { std::ofstream(tmp) << "x"; });
    });
    EXPECT_NE(m.find(folder.string() + ": cannot write: "), std::string::npos) << m;
    EXPECT_EQ(m.find("Success"), std::string::npos) << m;
    EXPECT_FALSE(fs::exists(folder.string() + ".partial"));
    // A writer that throws leaves no partial file either.
    EXPECT_THROW(write_atomically(dir_ / "w.png",
                                  [](const std::string& tmp) {
                                      std::ofstream(tmp) << "x";
                                      throw Error("disk full");
                                  }),
                 Error);
    EXPECT_FALSE(fs::exists(dir_ / "w.png.partial.png"));
}

TEST_F(OutputFile, BytesRoundTrip) {
    const std::vector<uint8_t> bytes = {0, 1, 2, 255};
    write_bytes((dir_ / "b").string(), bytes);
    EXPECT_EQ(read_bytes(dir_ / "b"), bytes);
    EXPECT_NE(message_of([&] { read_bytes(dir_ / "none"); }).find("not found"), std::string::npos);
    EXPECT_NE(message_of([&] { read_bytes(dir_); }).find("not a regular file"), std::string::npos);
}

}  // namespace
}  // namespace candela::app
