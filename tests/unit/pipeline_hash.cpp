#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "pipeline/AtomicFile.hpp"
#include "pipeline/Errors.hpp"
#include "pipeline/Hash.hpp"

using namespace rockslide;

// FIPS 180-4 / NIST example vectors.
TEST(Sha256, KnownVectors) {
    EXPECT_EQ(sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    EXPECT_EQ(sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
              "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
    EXPECT_EQ(sha256Hex(std::string(1000000, 'a')),
              "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, IncrementalEqualsWhole) {
    std::string s;
    for (int i = 0; i < 1000; ++i) s += static_cast<char>(i * 7);
    Sha256 h;
    for (std::size_t i = 0; i < s.size(); i += 37) h.update(s.substr(i, 37));
    EXPECT_EQ(h.hexDigest(), sha256Hex(s));
}

TEST(AtomicFile, WriteReplacesWholeAndLeavesNoTemp) {
    const auto dir = std::filesystem::temp_directory_path() / "rockslide_atomic_test";
    std::filesystem::remove_all(dir);
    writeFileAtomic(dir / "a.txt", "first");
    writeFileAtomic(dir / "a.txt", "second");
    EXPECT_EQ(readFile(dir / "a.txt"), "second");
    int n = 0;
    for (auto& e : std::filesystem::directory_iterator(dir)) { (void)e; ++n; }
    EXPECT_EQ(n, 1);
    EXPECT_EQ(sha256File(dir / "a.txt"), sha256Hex("second"));
}

TEST(AtomicFile, UncommittedPathIsRemovedAndTargetUntouched) {
    const auto dir = std::filesystem::temp_directory_path() / "rockslide_atomic_test2";
    std::filesystem::remove_all(dir);
    writeFileAtomic(dir / "b.tif", "old");
    {
        AtomicPath p(dir / "b.tif");
        std::ofstream(p.tempPath()) << "half-written";
        EXPECT_EQ(p.tempPath().extension(), ".tif");
    }
    EXPECT_EQ(readFile(dir / "b.tif"), "old");
    int n = 0;
    for (auto& e : std::filesystem::directory_iterator(dir)) { (void)e; ++n; }
    EXPECT_EQ(n, 1);
}

TEST(AtomicFile, MissingFileNamesThePath) {
    try {
        readFile("/nonexistent/rockslide/file.txt");
        FAIL();
    } catch (const IoError& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/rockslide/file.txt"), std::string::npos);
    }
}
