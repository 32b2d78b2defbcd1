// sha256_test.cpp — suite/sha256.h against the FIPS 180-4 example vectors
// (NIST CSRC "SHA256.pdf", "SHA256ShortMsg"): "", "abc", the 448-bit
// message and one million 'a'; streamed in pieces it gives the same digest.
#include "suite/sha256.h"

#include <string>

#include <gtest/gtest.h>

#include "tests/support/temp_dir.h"

namespace {

using tessera::suite::Sha256;
using tessera::suite::sha256Hex;

TEST(Sha256, StandardVectors) {
  EXPECT_EQ(sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256Hex(std::string(1000000, 'a')), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, StreamingInPiecesGivesTheSameDigest) {
  std::string text;
  for (int i = 0; i < 300; ++i) text += char('a' + i % 26);
  const std::string whole = sha256Hex(text);
  for (std::size_t split : {1u, 55u, 56u, 63u, 64u, 65u, 127u, 128u, 200u}) {
    Sha256 h;
    h.update(std::string_view(text).substr(0, split));
    h.update(std::string_view(text).substr(split));
    EXPECT_EQ(h.hex(), whole) << split;
  }
  for (std::size_t length : {55u, 56u, 57u, 63u, 64u, 119u, 120u}) {  // every padding case
    Sha256 bytewise;
    for (std::size_t i = 0; i < length; ++i) bytewise.update(std::string_view(text).substr(i, 1));
    EXPECT_EQ(bytewise.hex(), sha256Hex(text.substr(0, length))) << length;
  }
}

TEST(Sha256, FileHashIsTheBytesHash) {
  tessera::testing::TempDir dir("sha256_file");
  const std::string text(100000, 'x');
  {
    std::ofstream(dir / "f.bin", std::ios::binary) << text;
  }
  EXPECT_EQ(tessera::suite::sha256File(dir / "f.bin"), sha256Hex(text));
  EXPECT_THROW(tessera::suite::sha256File(dir / "missing"), std::exception);
}

}  // namespace
