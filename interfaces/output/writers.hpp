// Run outputs: series.csv, final.csv, VTK rectilinear-grid snapshots with a .pvd collection.
// Every file is written to a temporary name in the same folder and renamed into place, so a killed
// run never leaves a half-written file. No writer ever prints nan or inf: frames are checked by the
// solver before they reach here, and a non-finite value is a logic error (std::logic_error).
#pragma once

#include <filesystem>
#include <fstream>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "sim/core/frame.hpp"
#include "sim/core/scene.hpp"
#include "sim/run.hpp"

namespace pinblast {

// Writes `content` to `path` atomically (temporary file + rename). Throws std::runtime_error.
void write_file_atomic(const std::filesystem::path& path, const std::string& content);
// The same with the content streamed by fill (a failure inside it leaves the old file too).
void write_file_atomic_with(const std::filesystem::path& path,
                            const std::function<void(std::ostream&)>& fill);

// A folder that --out may not use: it holds something pinblast did not write.
class OutputFolderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Makes `dir` ready for a run, so no file of an earlier run is left to be read as this one's.
// Absent or empty: created. Holding an earlier run (scene.yaml, and nothing but what pinblast
// and tools/plot_fields.py write: the files below, summary.yaml, plots/*.png and the temporary
// files of an interrupted write): those are removed. Anything else: OutputFolderError naming the
// first entry pinblast did not write, and nothing is removed.
void prepare_output_folder(const std::filesystem::path& dir);

// DIR/summary.yaml: what the run did, for scripts (the numbers pinblast prints at the end, in
// full precision; null where a value has no meaning).
std::string format_summary_yaml(const RunSummary& sum, const Scene& scene);

// Observer that writes a run's output folder:
//   DIR/series.csv          a row per frame: the frame's scalars in order (header from the first;
//                           an empty scalar is an empty cell)
//   DIR/final.csv           a row per cell of the last frame: x, y, then the frame's fields
//   DIR/fields/NNNNNN.vtr   a snapshot per frame (if write_fields), cell data, RectilinearGrid
//   DIR/fields/run.pvd      the time collection, rewritten after every snapshot
//   DIR/probes.csv          probe readings, for scenes with probes: t_s, probe, p_gas_pa, T_gas_k,
//                           u_gas_m_s, v_gas_m_s, alpha_solid, u_solid_m_s, v_solid_m_s
//   DIR/particles.csv       the particle model's particles at every frame: t_s, id, x_m, y_m,
//                           u_m_s, v_m_s, mass_kg, radius_m, and omega_rad_s if the contacts
//                           are rough (the frames' ParticleColumns carry it)
// Both grow with the run, so neither is rewritten at every frame: the rows since the last frame go
// to a file of their own, DIR/probes/NNNNNN.csv and DIR/particles/NNNNNN.csv (same columns), as
// the run goes, and the last frame joins them into the one file and removes them. A run stopped
// on the way keeps every frame it finished, and no row is written twice.
// series.csv is rewritten atomically at every frame (it is small), so it always holds every
// frame so far.
class OutputWriter : public RunObserver {
 public:
  OutputWriter(std::filesystem::path dir, bool write_fields);
  void on_frame(const Frame& frame) override;
  // Buffers probe rows until the next frame writes them (DIR/probes/, joined at the last frame).
  void on_probes(double t, const std::vector<ProbeReading>& readings) override;

 private:
  // A file that grows with the run, written a frame's rows at a time (see above).
  class FrameChunks {
   public:
    FrameChunks(std::filesystem::path folder, std::filesystem::path joined, std::string header);
    // Writes the rows (after the header) as frame `index`'s file; empty rows write no file.
    void add(long index, const std::string& rows);
    // Joins every frame's rows after one header into the joined file and removes the frames'
    // files (nothing happens if add was never called; a header alone if no frame had rows).
    void join();
    // Replaces the header; before the first add only.
    void set_header(std::string header);

   private:
    std::filesystem::path folder_, joined_;
    std::string header_;
    std::vector<std::string> files_;  // the frames' files written so far
    bool used_ = false;
  };
  std::string probe_rows_;  // probes.csv rows since the last frame
  std::filesystem::path dir_;
  FrameChunks probes_, particles_;
  bool write_fields_;
  std::string series_;  // accumulated series.csv text
  std::vector<std::string> series_header_;
  std::vector<std::pair<double, std::string>> snapshots_;  // (t, file name) for the .pvd
  long frames_ = 0;  // frames written so far; names the next snapshot
};

// Appends particles.csv rows (t_s, id, x_m, y_m, u_m_s, v_m_s, mass_kg, radius_m, and omega_rad_s
// if p.omega is not empty) for one frame's particles.
// Throws std::logic_error on a non-finite value or columns of unequal length.
void append_particle_rows(std::string& out, double t, const ParticleColumns& p);

// Formats a cell-field frame as final.csv text (x_m, y_m cell centres then every field).
// Throws std::logic_error on a non-finite interior value or a malformed frame.
std::string format_cells_csv(const Frame& frame);

// Formats a frame as VTK XML RectilinearGrid (ASCII) text with cell data.
// Throws std::logic_error on a non-finite interior value or a malformed frame.
std::string format_vtr(const Frame& frame);

}  // namespace pinblast
