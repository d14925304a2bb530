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

#include <string>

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

/// The checkpoint file of `dir` read and checked (magic, version, checksum). Throws
/// InputError naming the file when there is none or it is not whole.
StateReader read_checkpoint(const std::string& dir);

}  // namespace lsma
