// A gtest fixture for tests that read and write files: a fresh directory per test under the
// system temp directory (removed afterwards), a write() helper, and the library's warnings
// collected in warnings() instead of dropped.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "candela/core/error.h"

namespace candela::testing {

class FileFixture : public ::testing::Test {
protected:
    void SetUp() override {
        static std::atomic<int> counter{0};
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = std::filesystem::temp_directory_path() /
               ("candela_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
                std::to_string(::getpid()) + "_" + std::to_string(counter++));
        std::filesystem::remove_all(dir_);
        std::filesystem::create_directories(dir_);
        warnings().clear();
        set_warning_sink([](const std::string& m) { warnings().push_back(m); });
    }
    void TearDown() override {
        set_warning_sink(nullptr);
        std::error_code ec;
        std::filesystem::remove_all(dir_, ec);
    }
    // Writes `text` to `name` (folders created) inside the test's directory; returns the path.
    std::string write(const std::string& name, const std::string& text) {
        std::filesystem::path p = dir_ / name;
        std::filesystem::create_directories(p.parent_path());
        std::ofstream(p, std::ios::binary) << text;
        return p.string();
    }
    static std::vector<std::string>& warnings() {
        static std::vector<std::string> w;
        return w;
    }

    std::filesystem::path dir_;
};

}  // namespace candela::testing
