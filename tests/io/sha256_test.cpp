// SHA-256 against the examples of FIPS 180-2 (Appendix B: one block, two blocks, a million 'a'),
// the empty message, and streaming in pieces of every size across block boundaries.
#include "cdds/io/sha256.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

using cdds::io::Sha256;
using cdds::io::sha256_hex;

TEST(Sha256, Fips180_2OneBlock) {
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(Sha256, Fips180_2TwoBlocks) {
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(Sha256, Fips180_2MillionA) {
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, EmptyMessage) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(Sha256, StreamingInPiecesEqualsOneUpdate) {
  std::string msg;
  for (int i = 0; i < 300; ++i) msg.push_back(static_cast<char>(i * 7 + 3));
  const std::string whole = sha256_hex(msg);
  for (size_t piece = 1; piece <= 130; ++piece) {
    Sha256 h;
    for (size_t at = 0; at < msg.size(); at += piece) h.update(msg.substr(at, piece));
    ASSERT_EQ(h.hex_digest(), whole) << "pieces of " << piece;
  }
}

TEST(Sha256, DigestResetsToTheEmptyMessage) {
  Sha256 h;
  h.update("abc");
  (void)h.digest();
  EXPECT_EQ(h.hex_digest(), sha256_hex(""));
}

TEST(Sha256, TheCpusExtensionsGiveThePortableDigests) {
  // Every length from 0 to 300 bytes (every padding case, one to five blocks) and 1 MB of
  // varied bytes; on a CPU without SHA extensions both sides are the portable code.
  std::string msg;
  for (int i = 0; i < 300; ++i) msg.push_back(static_cast<char>((i * 131 + 7) ^ (i >> 3)));
  for (size_t n = 0; n <= msg.size(); ++n)
    ASSERT_EQ(sha256_hex(msg.data(), n), cdds::io::sha256_hex_portable(msg.data(), n)) << n;
  std::string big(1 << 20, '\0');
  for (size_t i = 0; i < big.size(); ++i) big[i] = static_cast<char>((i * 2654435761u) >> 13);
  EXPECT_EQ(sha256_hex(big), cdds::io::sha256_hex_portable(big.data(), big.size()));
  EXPECT_EQ(cdds::io::sha256_hex_portable("abc", 3),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  std::printf("SHA-256 runs on %s here\n", cdds::io::sha256_implementation());
}
