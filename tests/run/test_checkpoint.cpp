// Checkpoint and restart of a dynamic run (run/checkpoint.hpp, docs/checkpoint.md): a run
// interrupted at any step and continued with --resume writes the files of the run that was
// never interrupted, byte for byte, whatever the thread counts of the two parts; and a
// checkpoint that is corrupt, truncated or of another deck is refused with a message that
// says which. The reference is the uninterrupted run of the same deck: the continuation must
// be that run, not close to it.
#include <gtest/gtest.h>
#include <omp.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../support/cli_process.hpp"
#include "lsma/core/error.hpp"
#include "lsma/core/state_archive.hpp"
#include "lsma/io/deck.hpp"
#include "lsma/run/checkpoint.hpp"
#include "lsma/run/dynamic_run.hpp"
#include "lsma/run/interrupt.hpp"
#include "lsma/run/problem.hpp"

namespace lsma {
namespace {

namespace fs = std::filesystem;
using test::read_text;
using test::write_text;

// A concrete block crushed between a held and a moving rough plate, a free wall with a mass
// and a ground spring thrown at its side, mass damping: every part of the state a run
// carries (Beeman's arrays, breaks and contact or softening, the walls' motion, friction
// anchors and contact points, the ledger's checks, a probe, a stop rule).
std::string block_deck(const std::string& material, const std::string& output) {
  return "[model]\nthickness = 0.025\n"
         "[[material]]\nE = 36e9\nnu = 0.18\ndensity = 2400.0\n" +
         material +
         "[mesh]\nkind = \"rectangle\"\nsize = [0.05, 0.1]\ncells = [10, 20]\n"
         "diagonal = \"alternating\"\n"
         "[fracture]\nmeasure = \"normal\"\ncontact = true\n"
         "[[wall]]\nname = \"bottom\"\npoint = [0.0, 0.0]\nnormal = [0.0, 1.0]\nfriction = 0.2\n"
         "[[wall]]\nname = \"top\"\npoint = [0.0, 0.1]\nnormal = [0.0, -1.0]\nfriction = 0.2\n"
         "kind = \"velocity\"\nvalue = [0.0, -4.0]\ntime = { kind = \"ramp\", t0 = 0.0, t1 = 10e-6 "
         "}\n"
         "[[wall]]\nname = \"side\"\npoint = [0.05001, 0.0]\nnormal = [-1.0, 0.0]\nmass = 0.05\n"
         "initial_velocity = [-1.0, 0.0]\nground_stiffness = 1e5\n"
         "[[probe]]\nname = \"load\"\nwall = \"top\"\nquantity = \"reaction_y\"\n"
         "[[stop]]\nname = \"late\"\nat_time = 1.9e-4\n"
         "[analysis]\ntype = \"dynamic\"\nend_time = 2e-4\ndt_safety = 0.4\nmass_damping = 500.0\n"
         "[output]\ncsv_interval = 7\nvtu_interval = 300\n" +
         output;
}

struct Material {
  const char* name;
  const char* keys;
};
const Material materials[] = {
    {"BrittleSprings", "critical_strain = 1.16e-4\n"},
    {"SofteningTriangles", "tensile_strength = 4.0e6\nfracture_energy = 60.0\n"}};

class Checkpoint : public ::testing::TestWithParam<Material> {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("lsma_checkpoint_" + std::to_string(::getpid()) + "_" + GetParam().name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    threads_ = omp_get_max_threads();
  }
  void TearDown() override {
    request_interrupt(0);
    omp_set_num_threads(threads_);
    fs::remove_all(dir_);
  }
  Deck deck(const std::string& output = "") const {
    return parse_deck(block_deck(GetParam().keys, output), (dir_ / "block.toml").string());
  }
  // The run into `out` (mode), on `threads` threads, interrupted (SIGTERM) after step
  // `interrupt_at` when > 0.
  DynamicRunResult run(const fs::path& out, OutputMode mode, int threads, long interrupt_at = 0,
                       const std::string& output = "") const {
    omp_set_num_threads(threads);
    Problem p = build_problem(deck(output));
    const StepObserver stop_at = [&](const ExplicitDynamics& sim) {
      if (sim.step_count() == interrupt_at) request_interrupt(SIGTERM);
    };
    DynamicRunResult r =
        run_dynamic(p, {out.string(), mode}, {}, interrupt_at > 0 ? stop_at : StepObserver{});
    request_interrupt(0);
    return r;
  }
  fs::path dir_;
  int threads_ = 1;
};

// Every file of the uninterrupted run, and the same in the continued one: the text files
// and the frames byte for byte, summary.json in all that describes the run's physics.
void expect_same_outputs(const fs::path& a, const fs::path& b) {
  std::vector<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(a))
    if (e.is_regular_file() && e.path().filename() != "summary.json" &&
        e.path().filename() != checkpoint_file_name)
      names.push_back(fs::relative(e.path(), a).string());
  ASSERT_GE(names.size(), 6u);  // csv, breaks, two indexes, frames
  for (const auto& n : names) {
    SCOPED_TRACE(n);
    ASSERT_TRUE(fs::exists(b / n));
    EXPECT_TRUE(read_text(a / n) == read_text(b / n)) << "files differ";
  }
  for (const auto& e : fs::recursive_directory_iterator(b)) {
    if (e.is_regular_file() && e.path().filename() != checkpoint_file_name) {
      EXPECT_TRUE(fs::exists(a / fs::relative(e.path(), b))) << "extra file " << e.path();
    }
  }
  const auto sa = nlohmann::json::parse(read_text(a / "summary.json"));
  const auto sb = nlohmann::json::parse(read_text(b / "summary.json"));
  for (const char* key : {"energy", "probes", "fracture", "walls", "status"}) {
    EXPECT_EQ(sa.contains(key), sb.contains(key)) << key;
    if (sa.contains(key) && sb.contains(key)) {
      EXPECT_EQ(sa.at(key), sb.at(key)) << key;
    }
  }
  ASSERT_TRUE(sa.contains("energy"));
  for (const char* key : {"steps", "end_time", "stopped_by", "frames", "dt"})
    EXPECT_EQ(sa.at("dynamics").at(key), sb.at("dynamics").at(key)) << key;
}

bool has_temporaries(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) return true;
  return false;
}

TEST_P(Checkpoint, AnInterruptedRunContinuedOnOtherThreadCountsWritesTheUninterruptedRunsFiles) {
  const fs::path whole = dir_ / "whole", parts = dir_ / "parts";
  const DynamicRunResult a = run(whole, OutputMode::fresh, 1);
  ASSERT_EQ(a.status, "completed");
  ASSERT_EQ(a.stopped_by, "late");
  ASSERT_GT(a.breaks.size(), 20u);  // the state that matters has grown
  ASSERT_TRUE(a.ledger_check.ok()) << a.ledger_check.violations_text();

  // Interrupted at a step that is no output step (csv every 7, frames every 300).
  const long at = 1001;
  const DynamicRunResult b = run(parts, OutputMode::fresh, 2, at);
  EXPECT_EQ(b.status, "interrupted");
  EXPECT_EQ(b.steps, at);
  EXPECT_EQ(b.signal, SIGTERM);
  EXPECT_TRUE(fs::exists(parts / checkpoint_file_name));
  EXPECT_FALSE(has_temporaries(parts));
  const auto sb = nlohmann::json::parse(read_text(parts / "summary.json"));
  EXPECT_EQ(sb["status"], "interrupted");
  EXPECT_NE(sb["reason"].get<std::string>().find("SIGTERM"), std::string::npos);

  const DynamicRunResult c = run(parts, OutputMode::resume, 1);
  EXPECT_EQ(c.status, "completed");
  EXPECT_EQ(c.resumed_from, at);
  EXPECT_EQ(c.steps, a.steps);
  EXPECT_EQ(c.breaks.size(), a.breaks.size());
  expect_same_outputs(whole, parts);
  EXPECT_EQ(nlohmann::json::parse(read_text(parts / "summary.json"))["resumed_from_step"], at);
}

// DynamicRun advanced in pieces of odd sizes (the Python module's Simulation.step) is the run
// of one run_dynamic call: the same files byte for byte, the same result; and the rows it
// records in memory are the rows of timeseries.csv, printed alike.
TEST_P(Checkpoint, AdvancingInPiecesWritesTheFilesOfOneRunAndRecordsItsRows) {
  const fs::path whole = dir_ / "whole", pieces = dir_ / "pieces";
  const DynamicRunResult a = run(whole, OutputMode::fresh, 1);
  ASSERT_EQ(a.status, "completed");
  omp_set_num_threads(2);
  Problem p = build_problem(deck());
  DynamicRun b(p, {pieces.string(), OutputMode::fresh});
  b.record_series(true);
  EXPECT_EQ(b.result().status, "running");
  const long sizes[] = {0, 1, 6, 13, 250, 7, 999};
  long calls = 0;
  for (bool ended = false; !ended; ++calls) {
    const long before = b.step(), n = sizes[calls % std::size(sizes)];
    ended = b.advance(n);
    if (!ended) {
      EXPECT_EQ(b.step(), before + n);
    }
    EXPECT_EQ(b.integrator().step_count(), b.step());
  }
  EXPECT_GT(calls, 10);
  EXPECT_TRUE(b.advance(5));  // an ended run stays where it ended
  EXPECT_EQ(b.step(), a.steps);
  const DynamicRunResult& r = b.result();
  EXPECT_EQ(r.status, "completed");
  EXPECT_EQ(r.stopped_by, a.stopped_by);
  EXPECT_EQ(r.breaks.size(), a.breaks.size());
  EXPECT_EQ(r.energy.total(), a.energy.total());
  expect_same_outputs(whole, pieces);

  // The recorded rows, printed as timeseries.csv prints them (%.9e; the balance %.3e).
  const std::vector<std::string> cols = b.series_columns();
  ASSERT_EQ(cols.size(), 16u);  // the ledger's 15 columns and the probe
  EXPECT_EQ(cols.front(), "time");
  EXPECT_EQ(cols.back(), "load");
  const std::vector<double>& rows = b.series();
  ASSERT_EQ(rows.size() % cols.size(), 0u);
  std::string text;
  for (const auto& c : cols) text += c + (&c == &cols.back() ? "\n" : ",");
  char buf[64];
  for (std::size_t at = 0; at < rows.size(); at += cols.size())
    for (std::size_t c = 0; c < cols.size(); ++c) {
      if (c == 1)
        std::snprintf(buf, sizeof buf, "%ld", static_cast<long>(rows[at + c]));
      else
        std::snprintf(buf, sizeof buf, c == 14 ? "%.3e" : "%.9e", rows[at + c]);
      text += buf;
      text += c + 1 == cols.size() ? "\n" : ",";
    }
  EXPECT_TRUE(text == read_text(whole / "timeseries.csv")) << "the recorded rows differ";
}

// A run that went on past its last checkpoint (killed, or completed) and is continued from
// it: the continuation cuts timeseries.csv and breaks.csv back to the checkpoint, removes
// the later frames and writes them again, the same.
TEST_P(Checkpoint, AContinuationFromAPeriodicCheckpointCutsTheFilesBackAndWritesThemAgain) {
  const fs::path whole = dir_ / "whole", again = dir_ / "again";
  ASSERT_EQ(run(whole, OutputMode::fresh, 1).status, "completed");
  ASSERT_EQ(run(again, OutputMode::fresh, 2, 0, "checkpoint_interval = 400\n").status, "completed");
  const std::string csv_before = read_text(again / "timeseries.csv");
  const DynamicRunResult c = run(again, OutputMode::resume, 2, 0, "checkpoint_interval = 400\n");
  EXPECT_EQ(c.resumed_from, 2000);  // the last multiple of 400 before the stop at 2124
  EXPECT_EQ(read_text(again / "timeseries.csv"), csv_before);
  expect_same_outputs(whole, again);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST_P(Checkpoint, ACorruptTruncatedOrForeignCheckpointIsRefusedSayingWhy) {
  const fs::path out = dir_ / "out";
  ASSERT_EQ(run(out, OutputMode::fresh, 1, 500).status, "interrupted");
  const fs::path ck = out / checkpoint_file_name;
  const std::string good = read_text(ck);
  auto resume_message = [&] { return error_of([&] { run(out, OutputMode::resume, 1); }); };

  std::string flipped = good;
  flipped[flipped.size() / 2] ^= 0x10;
  write_text(ck, flipped);
  EXPECT_NE(resume_message().find("checksum does not match"), std::string::npos)
      << resume_message();
  write_text(ck, good.substr(0, good.size() - 1000));
  EXPECT_NE(resume_message().find("checksum does not match"), std::string::npos);
  write_text(ck, "not a checkpoint");
  EXPECT_NE(resume_message().find("not an lsma checkpoint"), std::string::npos);
  std::string version = good;
  version[8] = 7;  // a version this lsma does not read (checked before the checksum)
  write_text(ck, version);
  EXPECT_NE(resume_message().find("format version 7"), std::string::npos) << resume_message();
  fs::remove(ck);
  EXPECT_NE(resume_message().find("no checkpoint to resume from"), std::string::npos);

  // Another deck: a different Young's modulus is named, as the deck's key.
  write_text(ck, good);
  const std::string other = error_of([&] {
    Deck d = parse_deck(block_deck(std::string(GetParam().keys) + "", ""), "other.toml");
    d.materials[0].E = 30e9;
    Problem p = build_problem(d);
    run_dynamic(p, {out.string(), OutputMode::resume}, {});
  });
  EXPECT_NE(other.find("another deck: key 'material.0.E'"), std::string::npos) << other;
  // A time series that is not the one the checkpoint recorded.
  const std::string csv = read_text(out / "timeseries.csv");
  std::string edited = csv;
  edited[edited.size() / 2] = edited[edited.size() / 2] == '1' ? '2' : '1';
  write_text(out / "timeseries.csv", edited);
  EXPECT_NE(resume_message().find("does not hold what the checkpoint recorded"), std::string::npos)
      << resume_message();
  write_text(out / "timeseries.csv", csv);
  // An end_time before the checkpoint's time leaves nothing to continue.
  const std::string early = error_of([&] {
    Deck d = deck();
    d.analysis.dynamic.end_time = 1e-5;
    Problem p = build_problem(d);
    run_dynamic(p, {out.string(), OutputMode::resume}, {});
  });
  EXPECT_NE(early.find("is before the checkpoint's time"), std::string::npos) << early;
  EXPECT_EQ(run(out, OutputMode::resume, 1).status, "completed");  // and whole again, it goes on
}

// The full form (damping, fracture) uses the forces before a break only inside the step: its
// checkpoint leaves their records empty. A file of before, which holds one value per point
// there, still continues to the uninterrupted run's files; a record of another length is
// refused, named.
TEST_P(Checkpoint, TheFullFormsForcesBeforeABreakAreLeftOutAndAnOlderFileWithThemContinues) {
  const fs::path whole = dir_ / "whole", parts = dir_ / "parts";
  ASSERT_EQ(run(whole, OutputMode::fresh, 1).status, "completed");
  ASSERT_EQ(run(parts, OutputMode::fresh, 1, 500).status, "interrupted");
  const fs::path ck = parts / checkpoint_file_name;
  const StateReader in = read_checkpoint(parts.string());
  const std::string record = "dynamics.internal_force_other.u";
  ASSERT_TRUE(in.has(record));
  EXPECT_EQ(in.count(record), 0);
  const long n = in.count("dynamics.velocity.u");
  ASSERT_GT(n, 100);
  auto with_record = [&](long values) {
    StateWriter out;
    for (const std::string& name : in.names()) {
      if (name == record)
        out.put(name, std::vector<double>(static_cast<std::size_t>(values), 1.5));
      else
        out.copy(in, name);
    }
    return out.bytes();
  };
  const std::string good = read_text(ck);
  write_text(ck, with_record(3));
  const std::string message = error_of([&] { run(parts, OutputMode::resume, 1); });
  EXPECT_NE(message.find("'" + record + "' holds 3 values, not one per point"), std::string::npos)
      << message;
  write_text(ck, with_record(n));
  EXPECT_EQ(run(parts, OutputMode::resume, 1).status, "completed");
  expect_same_outputs(whole, parts);
}

// Without damping or fracture the integrator runs its lean form (drift velocities, the
// velocities formed on demand: dynamics/explicit_dynamics.hpp), whose state is another set of
// arrays; a support and a step load, frames at every 40 steps.
TEST(CheckpointLean, AnUndampedElasticRunContinuesIntoTheUninterruptedRunsFiles) {
  const fs::path dir =
      fs::temp_directory_path() / ("lsma_checkpoint_lean_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const Deck d = parse_deck(
      "[model]\nthickness = 0.01\n[[material]]\nE = 210e9\nnu = 0.3\ndensity = 7800\n"
      "[mesh]\nkind = \"rectangle\"\nsize = [0.2, 0.02]\ncells = [20, 2]\n"
      "[[support]]\nset = \"left\"\nfix = [\"u\", \"v\", \"phi\"]\n"
      "[[load]]\nset = \"right\"\nfy = 100.0\n"
      "[[probe]]\nname = \"tip\"\nset = \"right\"\nquantity = \"v\"\n"
      "[analysis]\ntype = \"dynamic\"\nend_time = 1e-4\ndt = 1e-7\n"
      "[output]\ncsv_interval = 9\nvtu_interval = 40\n",
      "plate.toml");
  Problem a = build_problem(d), b = build_problem(d), c = build_problem(d);
  ASSERT_EQ(run_dynamic(a, (dir / "whole").string(), {}).status, "completed");
  const StepObserver stop_at = [](const ExplicitDynamics& sim) {
    if (sim.step_count() == 333) request_interrupt(SIGINT);
  };
  const DynamicRunResult r = run_dynamic(b, (dir / "parts").string(), {}, stop_at);
  request_interrupt(0);
  EXPECT_EQ(r.status, "interrupted");
  EXPECT_EQ(run_dynamic(c, {(dir / "parts").string(), OutputMode::resume}, {}).status, "completed");
  expect_same_outputs(dir / "whole", dir / "parts");
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Block, Checkpoint, ::testing::ValuesIn(materials),
                         [](const auto& info) { return std::string(info.param.name); });

// An archive assembled from another's records (the distributed run's checkpoint, parallel/
// distributed_checkpoint.hpp): the reader lists the records in the order they were written,
// with their lengths, and a record copied keeps its type and values, so that the assembled
// archive is the bytes of one written directly in the same order.
TEST(StateArchive, RecordsAreListedInWriteOrderAndCopiedAsTheyAre) {
  StateWriter w;
  w.put("z.doubles", std::vector<double>{1.5, -0.0, 3e300});
  w.put("a.longs", std::vector<long>{-7, 1L << 40});
  w.put("m.int", 42);
  w.put("b.flag", true);
  w.put("c.empty", std::vector<double>{});
  const StateReader in(w.bytes(), "in");
  EXPECT_EQ(in.names(),
            (std::vector<std::string>{"z.doubles", "a.longs", "m.int", "b.flag", "c.empty"}));
  EXPECT_EQ(in.count("z.doubles"), 3);
  EXPECT_EQ(in.count("c.empty"), 0);
  EXPECT_THROW(in.count("missing"), InputError);

  StateWriter copied, direct;
  for (const char* name : {"m.int", "z.doubles", "c.empty", "b.flag", "a.longs"})
    copied.copy(in, name);
  direct.put("m.int", 42);
  direct.put("z.doubles", std::vector<double>{1.5, -0.0, 3e300});
  direct.put("c.empty", std::vector<double>{});
  direct.put("b.flag", true);
  direct.put("a.longs", std::vector<long>{-7, 1L << 40});
  EXPECT_EQ(copied.bytes(), direct.bytes());
  const StateReader out(copied.bytes(), "out");
  std::vector<long> longs;
  out.get("a.longs", longs, 2);
  EXPECT_EQ(longs[1], 1L << 40);
  EXPECT_EQ(out.get_int("m.int"), 42);
  EXPECT_TRUE(out.get_bool("b.flag"));
  try {
    copied.copy(in, "missing");
    ADD_FAILURE() << "copied a record the archive lacks";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no record 'missing'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lsma
