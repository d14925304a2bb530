// `lsma partition DECK --ranks N,...` (parallel/partition_report.hpp): its counts hold the
// partition's identities, and bad rank counts are refused with one message and no file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "../support/cli_process.hpp"

namespace {

namespace fs = std::filesystem;
using lsma::test::CliResult;
using lsma::test::quoted;

const std::string ct_deck = std::string(LSMA_SOURCE_DIR) + "/examples/compact_tension/ct.toml";

fs::path scratch() {
  const fs::path d = fs::temp_directory_path() / ("lsma_partition_cli_" + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

CliResult partition(const std::string& args) {
  return lsma::test::run_program(LSMA_EXE, "partition " + quoted(ct_deck) + " " + args, scratch(),
                                 "");
}

// Every point is owned once (the owned mean times the ranks is the lattice's points); every
// ghost is sent by its owner once (the ranks' ghosts add up to the values they send); one rank
// exchanges nothing; more ranks own fewer points each.
TEST(PartitionCli, CountsHoldThePartitionsIdentities) {
  const fs::path json = scratch() / "partition.json";
  const CliResult r = partition("--ranks 1,2,3,16 --json " + quoted(json.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("2745 points"), std::string::npos) << r.out;
  const auto all = nlohmann::json::parse(lsma::test::read_text(json));
  ASSERT_EQ(all.size(), 4u);
  long previous_max = 1L << 40;
  for (const auto& j : all) {
    const int ranks = j["ranks"];
    SCOPED_TRACE(ranks);
    EXPECT_NEAR(j["owned"]["mean"].get<double>() * ranks, j["points"].get<double>(), 1e-9);
    EXPECT_NEAR(j["ghosts"]["mean"].get<double>() * ranks * 3 * sizeof(double),
                j["halo_bytes_per_step"].get<double>(), 1e-6);
    EXPECT_LE(j["boundary"]["max"].get<long>(), j["owned"]["max"].get<long>());
    EXPECT_LT(j["owned"]["max"].get<long>(), previous_max);
    previous_max = j["owned"]["max"];
    if (ranks == 1) {
      EXPECT_EQ(j["halo_bytes_per_step"].get<long>(), 0);
    } else {
      EXPECT_GT(j["neighbour_ranks"]["min"].get<long>(), 0);
    }
  }
}

TEST(PartitionCli, RankCountsOutsideThePointsAreRefused) {
  for (const std::string bad : {"0", "-3", "2746"}) {
    SCOPED_TRACE(bad);
    const fs::path json = scratch() / ("bad" + bad + ".json");
    const CliResult r = partition("--ranks 2," + bad + " --json " + quoted(json.string()));
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("--ranks " + bad + " outside [1, 2745]"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("ct.toml"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(json));
  }
  const CliResult r = partition("--ranks two");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--ranks"), std::string::npos) << r.err;
}

}  // namespace
