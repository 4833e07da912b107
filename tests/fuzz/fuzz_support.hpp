// tests/fuzz/fuzz_support.hpp — what the fuzz targets share: a per-process scratch directory the loaders read
// their input from (they take paths), reporting a broken promise, and a reader of fuzz bytes.
//
// A target reports a bug by abort() after printing what was wrong: libFuzzer then saves the input as a crash,
// and the replay main (replay_main.cpp) fails its ctest test.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <typeinfo>
#include <unistd.h>

namespace glint_fuzz {

[[noreturn]] inline void broken(const std::string& what) {
    std::fprintf(stderr, "\n*** glint fuzz: %s\n", what.c_str());
    std::fflush(stderr);
    std::abort();
}

// An exception the loaders do not promise (they promise SceneError only).
[[noreturn]] inline void unexpected(const std::exception& e, const char* where) {
    broken(std::string(where) + " threw " + typeid(e).name() + " (not glint::sim::SceneError): " + e.what());
}

// One directory per process (mkdtemp under $TMPDIR or /tmp), removed at exit. Inputs are written into it,
// over the previous one, so a run makes no garbage whatever its length.
class Workspace {
public:
    Workspace() {
        const char* tmp = std::getenv("TMPDIR");
        std::string pattern = std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/glint-fuzz-XXXXXX";
        if (mkdtemp(pattern.data()) == nullptr) broken("cannot create a scratch directory " + pattern);
        root_ = pattern;
    }
    ~Workspace() {
        std::error_code ec;
        std::filesystem::remove_all(root_, ec);
    }
    Workspace(const Workspace&) = delete;
    Workspace& operator=(const Workspace&) = delete;

    const std::filesystem::path& root() const { return root_; }

    // Writes bytes to root/relative (directories made as needed) and returns the path.
    std::string write(const std::string& relative, const std::uint8_t* data, std::size_t size) const {
        const std::filesystem::path p = root_ / relative;
        std::error_code ec;
        std::filesystem::create_directories(p.parent_path(), ec);
        std::ofstream out(p, std::ios::binary | std::ios::trunc);
        if (size != 0) out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
        out.close();
        if (!out) broken("cannot write the fuzz input to " + p.string());
        return p.string();
    }

    // Copies every regular file of `from` into root/to (when `from` exists: the test data of the source tree).
    void copy_files(const std::filesystem::path& from, const std::string& to) const {
        std::error_code ec;
        std::filesystem::create_directories(root_ / to, ec);
        for (const auto& e : std::filesystem::directory_iterator(from, ec))
            if (e.is_regular_file(ec))
                std::filesystem::copy_file(e.path(), root_ / to / e.path().filename(),
                                           std::filesystem::copy_options::overwrite_existing, ec);
    }

private:
    std::filesystem::path root_;
};

// Reads the fuzz input front to back; past its end every read is 0, so every input decodes to something.
class Bytes {
public:
    Bytes(const std::uint8_t* data, std::size_t size) : p_(data), end_(data + size) {}

    std::uint8_t u8() { return p_ < end_ ? *p_++ : 0; }
    std::uint16_t u16() {
        const unsigned lo = u8(), hi = u8();  // in this order (the operands of | are unsequenced)
        return static_cast<std::uint16_t>(lo | (hi << 8));
    }
    std::uint32_t u32() {
        const std::uint32_t lo = u16(), hi = u16();
        return lo | (hi << 16);
    }
    std::int16_t i16() { return static_cast<std::int16_t>(u16()); }
    std::int32_t i32() { return static_cast<std::int32_t>(u32()); }
    bool flag() { return (u8() & 1) != 0; }
    // In [0, n) for n >= 1.
    unsigned below(unsigned n) { return u8() % n; }
    bool empty() const { return p_ >= end_; }

private:
    const std::uint8_t* p_;
    const std::uint8_t* end_;
};

}  // namespace glint_fuzz
