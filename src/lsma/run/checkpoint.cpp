#include "lsma/run/checkpoint.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "lsma/core/error.hpp"
#include "lsma/run/output_dir.hpp"

namespace lsma {

nlohmann::json checkpoint_deck(const Deck& deck) {
  nlohmann::json j = deck.resolved();
  j.erase("output");
  j.erase("title");
  if (j.contains("analysis")) j["analysis"].erase("end_time");
  if (j.contains("mesh")) j["mesh"].erase("file");
  return j;
}

void save_run_identity(StateWriter& out, const Deck& deck, const Lattice& lat) {
  out.put("run.deck", checkpoint_deck(deck).dump());
  out.put("lattice.x0", lat.nodes.x0);
  out.put("lattice.y0", lat.nodes.y0);
  out.put("lattice.u", lat.nodes.u);
  out.put("lattice.v", lat.nodes.v);
  out.put("lattice.phi", lat.nodes.phi);
  out.put("lattice.block", lat.springs.block);
  std::vector<std::uint8_t> state(lat.springs.state.size());
  for (std::size_t s = 0; s < state.size(); ++s)
    state[s] = static_cast<std::uint8_t>(lat.springs.state[s]);
  out.put("lattice.spring_state", state);
  out.put("lattice.frame_weight", lat.springs.frame_weight);
}

namespace {

// The first key (flattened JSON pointer, as "/material/0/E") whose value differs.
std::string first_difference(const nlohmann::json& a, const nlohmann::json& b) {
  const nlohmann::json fa = a.flatten(), fb = b.flatten();
  for (const auto& [key, value] : fa.items())
    if (!fb.contains(key) || fb[key] != value) return key;
  for (const auto& [key, value] : fb.items())
    if (!fa.contains(key)) return key;
  return "";
}

std::string value_at(const nlohmann::json& flat, const std::string& key) {
  return flat.contains(key) ? flat[key].dump() : "absent";
}

}  // namespace

void restore_lattice(const StateReader& in, const Deck& deck, Lattice& lat) {
  const nlohmann::json mine = checkpoint_deck(deck);
  const std::string text = in.get_text("run.deck");
  const nlohmann::json theirs = nlohmann::json::parse(text, nullptr, false);
  if (theirs.is_discarded())
    throw InputError(in.source() + ": the checkpoint's deck record is not JSON (corrupt file)");
  if (theirs != mine) {
    const std::string key = first_difference(theirs, mine);
    std::string dotted = key;  // "/material/0/E" -> "material.0.E"
    for (char& c : dotted)
      if (c == '/') c = '.';
    if (!dotted.empty() && dotted.front() == '.') dotted.erase(0, 1);
    throw InputError(in.source() + ": written by a run of another deck: key '" + dotted + "' is " +
                     value_at(theirs.flatten(), key) + " there and " +
                     value_at(mine.flatten(), key) + " in " + deck.path +
                     " (only [output], analysis.end_time and the title may change on --resume)");
  }
  const long n = lat.n_nodes(), m = lat.n_springs();
  std::vector<double> x0, y0;
  in.get("lattice.x0", x0, n);
  in.get("lattice.y0", y0, n);
  if (x0 != lat.nodes.x0 || y0 != lat.nodes.y0)
    throw InputError(in.source() +
                     ": written for a mesh with other points than this deck's mesh (the mesh "
                     "file changed since)");
  in.get("lattice.u", lat.nodes.u, n);
  in.get("lattice.v", lat.nodes.v, n);
  in.get("lattice.phi", lat.nodes.phi, n);
  in.get("lattice.block", lat.springs.block, 9 * m);
  std::vector<std::uint8_t> state;
  in.get("lattice.spring_state", state, m);
  for (long s = 0; s < m; ++s) {
    if (state[s] > 1)
      throw InputError(in.source() + ": checkpoint spring state " + std::to_string(state[s]) +
                       " is not intact (0) or broken (1)");
    lat.springs.state[s] = static_cast<SpringState>(state[s]);
  }
  in.get("lattice.frame_weight", lat.springs.frame_weight);
  if (!lat.springs.frame_weight.empty() && static_cast<long>(lat.springs.frame_weight.size()) != m)
    throw InputError(in.source() + ": checkpoint record 'lattice.frame_weight' has " +
                     std::to_string(lat.springs.frame_weight.size()) +
                     " values where this run has " + std::to_string(m) + " springs");
}

void save_run_records(StateWriter& out, const RunRecords& r) {
  out.put("run.step", r.step);
  out.put("run.logged", r.logged);
  out.put("run.broken", r.broken);
  out.put("run.breaks_written", r.breaks_written);
  out.put("run.balance_ratio", r.balance_ratio);
  out.put("run.guard_max_work", r.guard_max_work);
  out.put("run.peak", r.peak);
  out.put("run.rows_below", r.rows_below);
  out.put("run.frame_steps", r.frame_steps);
  out.put("run.frame_times", r.frame_times);
  out.put("run.timeseries_bytes", r.timeseries_bytes);
  out.put("run.timeseries_crc", r.timeseries_crc);
  out.put("run.breaks_bytes", r.breaks_bytes);
  out.put("run.breaks_crc", r.breaks_crc);
}

RunRecords restore_run_records(const StateReader& in, std::size_t stops) {
  RunRecords r;
  r.guard_max_work = in.get_double("run.guard_max_work");
  r.step = in.get_long("run.step");
  r.logged = in.get_long("run.logged");
  r.broken = in.get_long("run.broken");
  r.breaks_written = in.get_long("run.breaks_written");
  r.balance_ratio = in.get_double("run.balance_ratio");
  in.get("run.peak", r.peak, static_cast<long>(stops));
  in.get("run.rows_below", r.rows_below, static_cast<long>(stops));
  in.get("run.frame_steps", r.frame_steps);
  in.get("run.frame_times", r.frame_times, static_cast<long>(r.frame_steps.size()));
  r.timeseries_bytes = in.get_long("run.timeseries_bytes");
  r.timeseries_crc = in.get_long("run.timeseries_crc");
  r.breaks_bytes = in.get_long("run.breaks_bytes");
  r.breaks_crc = in.get_long("run.breaks_crc");
  return r;
}

void rewind_output_dir(const std::string& dir, long step) {
  namespace fs = std::filesystem;
  remove_stale_temporaries(dir);
  std::error_code ec;
  const fs::path frames = fs::path(dir) / "frames";
  if (fs::is_directory(frames, ec))
    for (const auto& entry : fs::directory_iterator(frames, ec)) {
      const std::string name = entry.path().filename().string();
      long k = -1;
      if (std::sscanf(name.c_str(), "lattice_%ld.vtu", &k) == 1 ||
          std::sscanf(name.c_str(), "springs_%ld.vtu", &k) == 1)
        if (k > step) fs::remove(entry.path(), ec);
    }
  for (const char* f : {"lattice.vtu", "springs.vtu"}) fs::remove(fs::path(dir) / f);
  // A distributed run's final files: STEM.pvtu and its pieces STEM_pK.vtu.
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    for (const std::string stem : {"lattice", "springs"})
      if (name == stem + ".pvtu" || (name.rfind(stem + "_p", 0) == 0 && name.ends_with(".vtu")))
        fs::remove(entry.path(), ec);
  }
}

std::string frame_in_dir(const std::string& dir, const std::string& name) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(fs::path(dir) / name, ec)) return name;
  const bool pieces = name.ends_with(".pvtu");
  const std::string other =
      name.substr(0, name.size() - (pieces ? 5 : 4)) + (pieces ? ".vtu" : ".pvtu");
  return fs::exists(fs::path(dir) / other, ec) ? other : name;
}

StateReader read_checkpoint(const std::string& dir) {
  const std::filesystem::path path = std::filesystem::path(dir) / checkpoint_file_name;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(path.string() +
                     ": no checkpoint to resume from (a run writes one every "
                     "[output] checkpoint_interval steps and when it is interrupted)");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  if (!in) throw InputError(path.string() + ": cannot read the checkpoint");
  return StateReader(s.str(), path.string());
}

}  // namespace lsma
