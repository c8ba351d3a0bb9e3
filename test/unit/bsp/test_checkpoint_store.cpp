// Checkpoint stores: the file one replaces its record atomically, a torn file is rejected by
// the record's length and CRC, the memory one survives the task (CKP-20, CKP-21 in
// docs/sdd/checkpoint.md).
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "bsp/checkpoint_store.hpp"
#include "fsw/checkpoint/checkpoint.hpp"

namespace {

using namespace spinhold;

checkpoint::Bytes record(std::uint32_t cycle) {
  checkpoint::Record r;
  r.fingerprint = 7;
  r.cycle = cycle;
  r.zone_count = 1;
  r.zone_scale.fill(1.0);
  checkpoint::Bytes b{};
  checkpoint::encode(r, b);
  return b;
}

// Reads the store and decodes: the record's cycle, or -1 - status if rejected or absent.
long read_cycle(bsp::CheckpointStore& s) {
  std::uint8_t buf[bsp::kMaxCheckpointBytes];
  std::size_t n = 0;
  bsp::FileResult io;
  if (s.read(buf, sizeof buf, n, io) != bsp::StoreRead::kRecord) return -100;
  checkpoint::Record r;
  const checkpoint::Status st = checkpoint::decode(buf, n, 7, 1, r);
  return st == checkpoint::Status::kPending ? static_cast<long>(r.cycle) : -1 - static_cast<long>(st);
}

std::string temp_dir() {
  char tmpl[] = "/tmp/spinhold-ckp-XXXXXX";
  const char* d = ::mkdtemp(tmpl);
  return d != nullptr ? d : "";
}

TEST(CheckpointStore, FileRoundTripAndReplace) {
  const std::string dir = temp_dir();
  ASSERT_FALSE(dir.empty());
  const std::string path = dir + "/fsw.ckp";
  bsp::FileCheckpointStore s;
  ASSERT_TRUE(s.open(path.c_str()).ok);
  EXPECT_EQ(read_cycle(s), -100);  // absent
  std::uint8_t buf[8];
  std::size_t n = 1;
  bsp::FileResult io;
  EXPECT_EQ(s.read(buf, sizeof buf, n, io), bsp::StoreRead::kAbsent);
  EXPECT_EQ(n, 0u);
  const checkpoint::Bytes a = record(10), b = record(20);
  ASSERT_TRUE(s.write(a.data(), a.size()).ok);
  EXPECT_EQ(read_cycle(s), 10);
  ASSERT_TRUE(s.write(b.data(), b.size()).ok);
  EXPECT_EQ(read_cycle(s), 20);
  EXPECT_NE(::access((path + ".tmp").c_str(), F_OK), 0);  // renamed away
  // A crash between writing the temporary and the rename leaves the old record whole.
  FILE* f = std::fopen((path + ".tmp").c_str(), "wb");
  ASSERT_NE(f, nullptr);
  std::fwrite(a.data(), 1, a.size() / 2, f);
  std::fclose(f);
  EXPECT_EQ(read_cycle(s), 20);
  std::system(("rm -rf " + dir).c_str());
}

// A torn record (cut short, or its end from another record) is rejected, never half-read.
TEST(CheckpointStore, TornFileIsRejected) {
  const std::string dir = temp_dir();
  const std::string path = dir + "/fsw.ckp";
  bsp::FileCheckpointStore s;
  ASSERT_TRUE(s.open(path.c_str()).ok);
  const checkpoint::Bytes a = record(10), b = record(20);
  FILE* f = std::fopen(path.c_str(), "wb");
  std::fwrite(a.data(), 1, a.size() - 100, f);
  std::fclose(f);
  EXPECT_EQ(read_cycle(s), -1 - static_cast<long>(checkpoint::Status::kBadLength));
  f = std::fopen(path.c_str(), "wb");
  std::fwrite(b.data(), 1, 600, f);
  std::fwrite(a.data() + 600, 1, a.size() - 600, f);
  std::fclose(f);
  EXPECT_EQ(read_cycle(s), -1 - static_cast<long>(checkpoint::Status::kBadCrc));
  f = std::fopen(path.c_str(), "wb");  // longer than any record
  for (int i = 0; i < 5; ++i) std::fwrite(a.data(), 1, a.size(), f);
  std::fclose(f);
  std::uint8_t buf[bsp::kMaxCheckpointBytes];
  std::size_t n = 0;
  bsp::FileResult io;
  EXPECT_EQ(s.read(buf, sizeof buf, n, io), bsp::StoreRead::kError);
  EXPECT_NE(std::strstr(io.message, "larger than"), nullptr) << io.message;
  std::system(("rm -rf " + dir).c_str());
}

// A writer killed at an arbitrary moment (SIGKILL, 30 times) leaves a whole record: the one
// before or the one being written.
TEST(CheckpointStore, KilledWriterLeavesAWholeRecord) {
  const std::string dir = temp_dir();
  const std::string path = dir + "/fsw.ckp";
  bsp::FileCheckpointStore s;
  ASSERT_TRUE(s.open(path.c_str()).ok);
  const checkpoint::Bytes first = record(1);
  ASSERT_TRUE(s.write(first.data(), first.size()).ok);
  for (int trial = 0; trial < 30; ++trial) {
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      for (std::uint32_t c = 2;; ++c) {
        const checkpoint::Bytes r = record(c);
        if (!s.write(r.data(), r.size()).ok) _exit(3);
      }
    }
    ::usleep(static_cast<useconds_t>(1000 + 977 * trial % 9000));
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status));
    EXPECT_GE(read_cycle(s), 1) << "trial " << trial;
  }
  std::system(("rm -rf " + dir).c_str());
}

// CKP-21: a path that cannot hold a checkpoint is refused at open, saying what and why.
TEST(CheckpointStore, BadPathsAreRefused) {
  bsp::FileCheckpointStore s;
  bsp::FileResult r = s.open("/nonexistent-dir-spinhold/fsw.ckp");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(std::strstr(r.message, "/nonexistent-dir-spinhold/fsw.ckp"), nullptr) << r.message;
  EXPECT_NE(std::strstr(r.message, "directory"), nullptr) << r.message;
  r = s.open("/tmp");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(std::strstr(r.message, "not a regular file"), nullptr) << r.message;
  r = s.open("");
  EXPECT_FALSE(r.ok);
  const std::string longer(300, 'a');
  EXPECT_FALSE(s.open(longer.c_str()).ok);
  const checkpoint::Bytes a = record(1);
  EXPECT_FALSE(s.write(a.data(), a.size()).ok);  // never opened successfully
}

TEST(CheckpointStore, MemoryStoreKeepsTheLastRecord) {
  bsp::MemoryCheckpointStore m;
  EXPECT_EQ(read_cycle(m), -100);
  const checkpoint::Bytes a = record(5), b = record(6);
  ASSERT_TRUE(m.write(a.data(), a.size()).ok);
  ASSERT_TRUE(m.write(b.data(), b.size()).ok);
  EXPECT_EQ(read_cycle(m), 6);
  m.data()[3] ^= 1u;
  EXPECT_EQ(read_cycle(m), -1 - static_cast<long>(checkpoint::Status::kBadCrc));
  std::uint8_t small[16];
  std::size_t n = 0;
  bsp::FileResult io;
  EXPECT_EQ(m.read(small, sizeof small, n, io), bsp::StoreRead::kError);
}

}  // namespace
