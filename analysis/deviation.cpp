#include "analysis/deviation.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <future>
#include <mutex>
#include <string>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/huge_pages.hpp"
#include "core/telemetry.hpp"

namespace magnav {

namespace {

// RFC 4180: a cell with a comma, quote or newline is quoted, its quotes doubled.
void append_quoted(std::string& out, const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) {
    out += s;
    return;
  }
  out += '"';
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
}

}  // namespace

namespace {

// The samples deviation.csv has a row for: on the track, with an error.
bool deviation_row_at(const AlignedRun& run, std::size_t i) {
  return run.place[i] == Placement::on_track && std::isfinite(run.e_mm[i]);
}

// The names of the regions holding s_lap, "; "-separated. They change only where s crosses
// a region's end, so the text is kept for the last set of regions (a bit mask while there
// are at most 64), and fresh() says whether the last at() changed it.
class RegionNames {
 public:
  explicit RegionNames(const Track& track) : track_(track), cacheable_(track.regions.size() <= 64) {}

  const std::string& at(double s_lap) {
    uint64_t mask = 0;
    if (cacheable_) {
      for (std::size_t k = 0; k < track_.regions.size(); ++k) {
        if (region_holds(track_.regions[k], s_lap, track_.length_mm)) mask |= uint64_t{1} << k;
      }
      fresh_ = !valid_ || mask != mask_;
      if (!fresh_) return names_;
    }
    names_.clear();
    for (const TrackRegion& r : track_.regions) {
      if (!region_holds(r, s_lap, track_.length_mm)) continue;
      if (!names_.empty()) names_ += "; ";
      names_ += r.name;
    }
    mask_ = mask;
    valid_ = cacheable_;
    fresh_ = true;
    return names_;
  }
  bool fresh() const { return fresh_; }

 private:
  const Track& track_;
  bool cacheable_;
  bool valid_ = false, fresh_ = true;
  uint64_t mask_ = 0;
  std::string names_;
};

constexpr const char* kHeader = "t_s,lap,s_mm,e_mm,heading_err_rad,region\n";

// Rows [begin, end) of the CSV (no header) in pieces: `flush(piece)` hears each ~1 MB piece
// and the last, in order. Times are the log's own, written so they read back exactly;
// s and e to 0.1 um and the heading error to 1 urad (deviation.hpp).
template <class Flush>
void deviation_rows(const AlignedRun& run, const Track& track, std::size_t begin, std::size_t end, std::string& out,
                    Flush flush) {
  constexpr std::size_t kPiece = std::size_t{1} << 20;
  RegionNames regions(track);
  std::string cell;  // the region cell: the names quoted as RFC 4180 asks, redone when they change
  const bool has_heading = !run.heading_err_rad.empty();
  for (std::size_t i = begin; i < end; ++i) {
    if (!deviation_row_at(run, i)) continue;
    const double s_lap = run.s_in_lap_mm(i);
    // The numbers through a cursor into one buffer (five numbers of at most 32 bytes).
    char buf[5 * 33];
    char* p = buf;
    if (std::isfinite(run.t_s[i])) p = write_csv_number(p, run.t_s[i]);  // empty without a clock
    *p++ = ',';
    p = std::to_chars(p, p + 12, run.lap[i]).ptr;  // an int: the digits a double of it would give
    *p++ = ',';
    p = write_csv_number_rounded(p, s_lap, RoundedDecimals::four);
    *p++ = ',';
    p = write_csv_number_rounded(p, run.e_mm[i], RoundedDecimals::four);
    *p++ = ',';
    if (has_heading && std::isfinite(run.heading_err_rad[i])) {
      p = write_csv_number_rounded(p, run.heading_err_rad[i], RoundedDecimals::six);
    }
    *p++ = ',';
    out.append(buf, static_cast<std::size_t>(p - buf));
    const std::string& names = regions.at(s_lap);
    if (regions.fresh()) cell.clear(), append_quoted(cell, names);
    out += cell;
    out += '\n';
    if (out.size() >= kPiece) flush(out);
  }
  flush(out);
}

// About 70 bytes a row.
constexpr std::size_t kRowBytes = 72;

}  // namespace

DeviationColumns deviation_columns(const AlignedRun& run, const Track& track) {
  DeviationColumns d;
  // Sized once for its rows (a million rows' columns grown by doubling would copy and
  // fault in half as much again).
  std::size_t rows = 0;
  for (std::size_t i = 0; i < run.t_s.size(); ++i) rows += deviation_row_at(run, i);
  for (auto* c : {&d.t_s, &d.s_mm, &d.e_mm, &d.heading_err_rad}) reserve_with_huge_pages(*c, rows);
  for (auto* c : {&d.lap, &d.region}) reserve_with_huge_pages(*c, rows);
  d.regions.push_back("");
  RegionNames regions(track);
  int code = 0;
  const bool has_heading = !run.heading_err_rad.empty();
  for (std::size_t i = 0; i < run.t_s.size(); ++i) {
    if (!deviation_row_at(run, i)) continue;
    const double s_lap = run.s_in_lap_mm(i);
    d.t_s.push_back(run.t_s[i]);
    d.lap.push_back(run.lap[i]);
    d.s_mm.push_back(s_lap);
    d.e_mm.push_back(run.e_mm[i]);
    d.heading_err_rad.push_back(has_heading ? run.heading_err_rad[i] : NAN);
    const std::string& names = regions.at(s_lap);
    if (regions.fresh()) {
      const auto it = std::find(d.regions.begin(), d.regions.end(), names);
      code = static_cast<int>(it - d.regions.begin());
      if (it == d.regions.end()) d.regions.push_back(names);
    }
    d.region.push_back(code);
  }
  return d;
}

std::string deviation_csv(const AlignedRun& run, const Track& track) {
  std::string out = kHeader;
  out.reserve(64 + run.t_s.size() * kRowBytes);  // sized once, not regrown
  deviation_rows(run, track, 0, run.t_s.size(), out, [](std::string&) {});
  return out;
}

void write_deviation_csv(const std::string& path, const AlignedRun& run, const Track& track,
                         const Parallelism& parallelism) {
  AtomicFileWriter file(path);
  file.append(kHeader);
  const std::size_t n = run.t_s.size();
  constexpr std::size_t kThreadRows = 100000;
  if (n < kThreadRows || !parallelism.parallel()) {  // a short log is done before a thread would start
    std::string piece;
    deviation_rows(run, track, 0, n, piece, [&](std::string& p) {
      file.append(p);
      p.clear();
    });
    file.commit();
    return;
  }
  // A long log in chunks that both cores format, each taking the next, into a few slots
  // that this thread writes in order and hands back: the cores stay busy to the end (two
  // fixed halves left one waiting for the other), and the text in memory is a few chunks,
  // reused, not half the file in fresh pages. A chunk is claimed only while its slot is
  // free (its chunk kSlots before is written), so the writer never waits on itself.
  constexpr std::size_t kChunkRows = 16384, kSlots = 4;  // ~1.2 MB of text a chunk
  const std::size_t chunks = (n + kChunkRows - 1) / kChunkRows;
  struct Slot {
    std::string text;
    bool ready = false;
  };
  std::array<Slot, kSlots> slots;
  std::mutex mu;
  std::condition_variable changed;
  std::size_t next = 0, written = 0;  // guarded by mu
  const auto format_chunk = [&](std::size_t k) {
    Slot& slot = slots[k % kSlots];
    slot.text.clear();
    deviation_rows(run, track, k * kChunkRows, std::min(n, (k + 1) * kChunkRows), slot.text, [](std::string&) {});
    {
      const std::lock_guard<std::mutex> lock(mu);
      slot.ready = true;
    }
    changed.notify_all();
  };
  const auto claimable = [&] { return next < chunks && next < written + kSlots; };
  // The helper formats chunks until none is left; the future joins in its destructor, also
  // if this thread throws (a chunk it is formatting then has nobody waiting on it).
  std::future<void> helper = start_beside(parallelism, [&] {
    for (;;) {
      std::unique_lock<std::mutex> lock(mu);
      changed.wait(lock, [&] { return claimable() || next >= chunks; });
      if (next >= chunks) return;
      const std::size_t k = next++;
      lock.unlock();
      format_chunk(k);
    }
  });
  // Should this thread throw (a full disk, say), the helper is told nothing is left before
  // the future's destructor waits for it (declared after it: it runs first).
  struct StopHelper {
    std::mutex& mu;
    std::condition_variable& changed;
    std::size_t& next;
    std::size_t chunks;
    ~StopHelper() {
      {
        const std::lock_guard<std::mutex> lock(mu);
        next = chunks;
      }
      changed.notify_all();
    }
  } stop{mu, changed, next, chunks};
  while (written < chunks) {
    std::unique_lock<std::mutex> lock(mu);
    Slot& due = slots[written % kSlots];
    if (!due.ready && claimable()) {  // nothing to write yet: format one too
      const std::size_t k = next++;
      lock.unlock();
      format_chunk(k);
      continue;
    }
    changed.wait(lock, [&] { return due.ready; });
    lock.unlock();
    file.append(due.text);
    lock.lock();
    due.ready = false;
    ++written;
    lock.unlock();
    changed.notify_all();
  }
  helper.get();
  file.commit();
}

}  // namespace magnav
