// Checkpoints of a dynamic run (docs/checkpoint.md): DIR/checkpoint.lsma, one archive
// (core/state_archive.hpp) with everything a continuation needs to take the same steps as
// the uninterrupted run, bit for bit:
//   run.*           the deck it was written for, the step, the run loop's own state and how
//                   far timeseries.csv and breaks.csv had been written (bytes and CRC-32)
//   lattice.*       the reference positions (to recognise the mesh) and what the run
//                   changes: u, v, phi, the springs' blocks, states and frame weights
//   dynamics.*, fracture.*, contact.*, softening.*, walls.*, ledger_check.*  their owners'
// This file has what belongs to no one part: the file's name, the deck's fingerprint and
// the lattice's records.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "lsma/core/state_archive.hpp"
#include "lsma/io/deck.hpp"
#include "lsma/lattice/lattice.hpp"

namespace lsma {

inline constexpr const char* checkpoint_file_name = "checkpoint.lsma";

/// The deck as the checkpoint compares it: the resolved deck without what a continuation may
/// change (the [output] table, analysis.end_time, the title) and without the mesh file's
/// name (the mesh is compared by its points).
nlohmann::json checkpoint_deck(const Deck& deck);

/// Records "run.deck" and the lattice's.
void save_run_identity(StateWriter& out, const Deck& deck, const Lattice& lat);
/// Refuses (InputError naming the checkpoint, and the first key that differs) a checkpoint
/// of another deck or mesh, and restores the lattice's arrays.
void restore_lattice(const StateReader& in, const Deck& deck, Lattice& lat);

/// The run loop's own records ("run.*" but run.deck), written after the parts' records:
/// what DynamicRun carries from step to step besides the integrator and the fracture (the
/// stop rules' memory, the frames written, how far the break log has been streamed) and how
/// far timeseries.csv and breaks.csv had come. The distributed run writes the same records
/// (parallel/distributed_checkpoint.hpp).
struct RunRecords {
  long step = 0;
  long logged = 0;          // break log entries the stop rules have seen
  long broken = 0;          // springs broken by their strain
  long breaks_written = 0;  // break log entries in breaks.csv
  double balance_ratio = 0;
  double guard_max_work = 0;      // run/run_guard.hpp
  std::vector<double> peak;       // per [[stop]]: probe rules' max |value| over the rows
  std::vector<long> rows_below;   // per [[stop]]: probe rules' consecutive rows below
  std::vector<long> frame_steps;  // the frames written
  std::vector<double> frame_times;
  long timeseries_bytes = 0, timeseries_crc = 0;  // StreamedFile::bytes(), crc()
  long breaks_bytes = 0, breaks_crc = 0;          // 0 without breaks.csv
};
void save_run_records(StateWriter& out, const RunRecords& r);
/// The records of a run with `stops` [[stop]] rules (InputError naming a record that is
/// missing or of another length).
RunRecords restore_run_records(const StateReader& in, std::size_t stops);

/// A run's folder back to the checkpoint of step `step`: the temporaries of a killed run,
/// the frames written after the step (one process's .vtu, a distributed run's .pvtu and its
/// pieces) and the final lattice and springs files removed (timeseries.csv and breaks.csv
/// are cut back by their StreamedFile).
void rewind_output_dir(const std::string& dir, long step);
/// The name a .pvd index gives the frame `name` of DIR ("frames/lattice_0000100.vtu", or a
/// distributed run's "....pvtu"): `name`, or the frame's other form where DIR holds that one
/// instead (a continuation on another number of ranks keeps the frames written before its
/// checkpoint as they were written).
std::string frame_in_dir(const std::string& dir, const std::string& name);

/// The checkpoint file of `dir` read and checked (magic, version, checksum). Throws
/// InputError naming the file when there is none or it is not whole.
StateReader read_checkpoint(const std::string& dir);

}  // namespace lsma
