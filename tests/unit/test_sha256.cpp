#include <gtest/gtest.h>

#include "engine/edit/persistence/sha256.h"
#include "tests/unit/support.h"

// FIPS 180-4 / NIST test vectors.
TEST(Sha256, matches_the_nist_vectors) {
    EXPECT_EQ(lapedit::sha256_hex(""),
              "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    EXPECT_EQ(lapedit::sha256_hex("abc"),
              "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    EXPECT_EQ(lapedit::sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
              "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
    EXPECT_EQ(lapedit::sha256_hex(std::string(1000000, 'a')),
              "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

// A file is hashed in 64 KiB chunks, never read whole: the same digest at every length around
// the block and chunk boundaries.
TEST(Sha256, a_file_hashed_in_chunks_has_the_digest_of_its_bytes) {
    EXPECT_EQ(
        lapedit::sha256_file(lapedit::test::write_temp_file("a.txt", std::string(1000000, 'a'))),
        "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
    for (const size_t n : {0u, 1u, 55u, 56u, 63u, 64u, 65u, 65535u, 65536u, 65537u, 200001u}) {
        std::string bytes(n, '\0');
        for (size_t i = 0; i < n; ++i)
            bytes[i] = static_cast<char>((i * 131 + 7) % 251);
        EXPECT_EQ(lapedit::sha256_file(lapedit::test::write_temp_file("b.bin", bytes)),
                  lapedit::sha256_hex(bytes))
            << n;
    }
}
