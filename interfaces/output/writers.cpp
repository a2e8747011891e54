#include "interfaces/output/writers.hpp"

#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <utility>

namespace pinblast {

namespace fs = std::filesystem;

namespace {

// Shortest text that reads back to the same double, so outputs can be compared bit for bit.
void append_number(std::string& out, double v) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  if (ec != std::errc{}) throw std::logic_error("pinblast output: cannot format a number");
  out.append(buf, end);
}

std::string number(double v) {
  std::string s;
  append_number(s, v);
  return s;
}

void require_finite(double v, std::string_view column) {
  if (!std::isfinite(v)) {
    throw std::logic_error("pinblast output: non-finite value " +
                           std::string(std::isnan(v) ? "nan" : "inf") + " in column '" +
                           std::string(column) + "'");
  }
}

// A name with a separator, quote or line break would silently shift every later column.
void require_csv_name(const std::string& name) {
  if (name.find_first_of(",\"\r\n") != std::string::npos) {
    throw std::logic_error("pinblast output: column name '" + name + "' cannot be written to CSV");
  }
}

std::string xml_escaped(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// Only the interior is written, so only the interior is checked: ghost cells may legitimately hold
// whatever the boundary conditions left there.
void require_valid_fields(const Frame& frame) {
  if (frame.grid == nullptr) throw std::logic_error("pinblast output: frame without a grid");
  const Grid& g = *frame.grid;
  if (g.nx < 1 || g.ny < 1) throw std::logic_error("pinblast output: frame grid has no cells");
  require_finite(frame.t, "t");
  for (const NamedField& f : frame.fields) {
    if (f.data == nullptr)
      throw std::logic_error("pinblast output: field '" + f.name + "' has no data");
    if (f.data->rows() != g.nx + 2 || f.data->cols() != g.ny + 2) {
      throw std::logic_error("pinblast output: field '" + f.name + "' does not match the grid");
    }
    const Field& a = *f.data;
    for (int j = 1; j <= g.ny; ++j) {
      for (int i = 1; i <= g.nx; ++i) {
        if (!std::isfinite(a(i, j))) {
          throw std::logic_error("pinblast output: non-finite value " +
                                 std::string(std::isnan(a(i, j)) ? "nan" : "inf") + " in column '" +
                                 f.name + "' at cell i=" + std::to_string(i - 1) +
                                 " j=" + std::to_string(j - 1) + " (0-based interior index)");
        }
      }
    }
  }
}

void require_valid_scalars(const Frame& frame) {
  for (const NamedScalar& s : frame.scalars) {
    require_csv_name(s.name);
    if (s.value) require_finite(*s.value, s.name);
  }
}

// The file of frame `index` in a folder of per-frame files: NNNNNN and the extension.
std::string frame_file_name(long index, const char* extension) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06ld%s", index, extension);
  return buf;
}

void create_folder(const fs::path& folder) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) {
    throw std::runtime_error("cannot create output folder " + folder.string() + ": " +
                             ec.message());
  }
}

std::string format_pvd(const std::vector<std::pair<double, std::string>>& snapshots) {
  std::string out =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  for (const auto& [t, file] : snapshots) {
    out += "    <DataSet timestep=\"" + number(t) + "\" group=\"\" part=\"0\" file=\"" +
           xml_escaped(file) + "\"/>\n";
  }
  out += "  </Collection>\n</VTKFile>\n";
  return out;
}

void append_coordinates(std::string& out, const char* name, int n, double d) {
  out += "        <DataArray type=\"Float64\" Name=\"";
  out += name;
  out += "\" format=\"ascii\">\n          ";
  for (int k = 0; k <= n; ++k) {
    if (k > 0) out += ' ';
    append_number(out, k * d);
  }
  out += "\n        </DataArray>\n";
}

// What pinblast (and tools/plot_fields.py) write in an output folder, and nothing else: the
// run's files, the folders of per-frame files and pictures, and the temporary files of a write
// that was interrupted (".NAME.tmp.PID").
bool is_temporary_of(const std::string& name, std::string_view written) {
  const std::string prefix = "." + std::string(written) + ".tmp.";
  return name.size() > prefix.size() && name.rfind(prefix, 0) == 0 &&
         name.find_first_not_of("0123456789", prefix.size()) == std::string::npos;
}

bool is_frame_file(const std::string& name, std::string_view extension) {
  return name.size() == 6 + extension.size() && name.find_first_not_of("0123456789") == 6 &&
         name.substr(6) == extension;
}

bool written_in_subfolder(const std::string& folder, const std::string& name) {
  // NNNNNN.ext, or its temporary .NNNNNN.ext.tmp.PID
  const auto base = [&](std::string_view ext) {
    const std::string frame = name.substr(name.empty() || name[0] != '.' ? 0 : 1, 6 + ext.size());
    return is_frame_file(frame, ext) && (name == frame || is_temporary_of(name, frame));
  };
  if (folder == "fields")
    return base(".vtr") || name == "run.pvd" || is_temporary_of(name, "run.pvd");
  if (folder == "probes" || folder == "particles") return base(".csv");
  if (folder == "plots") return name.size() > 4 && name.substr(name.size() - 4) == ".png";
  return false;
}

constexpr std::string_view kRunFiles[] = {"scene.yaml", "summary.yaml", "series.csv",
                                          "final.csv",  "probes.csv",   "particles.csv"};
constexpr std::string_view kRunFolders[] = {"fields", "probes", "particles", "plots"};

// The first entry of an earlier run's folder pinblast did not write ("" if none); fills `ours`
// with every entry to remove, files before the folders holding them.
std::string foreign_entry(const fs::path& dir, std::vector<fs::path>& ours) {
  std::vector<fs::path> folders;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    const fs::file_status st = e.symlink_status();
    const auto in = [&](const auto& names) {
      for (const std::string_view n : names)
        if (name == n) return true;
      return false;
    };
    bool temporary = false;
    for (const std::string_view n : kRunFiles) temporary = temporary || is_temporary_of(name, n);
    if (fs::is_regular_file(st) && (in(kRunFiles) || temporary)) {
      ours.push_back(e.path());
    } else if (fs::is_directory(st) && in(kRunFolders)) {
      for (const fs::directory_entry& f : fs::directory_iterator(e.path())) {
        const std::string inner = f.path().filename().string();
        if (!fs::is_regular_file(f.symlink_status()) || !written_in_subfolder(name, inner))
          return (fs::path(name) / inner).string();
        ours.push_back(f.path());
      }
      folders.push_back(e.path());
    } else {
      return name;
    }
  }
  ours.insert(ours.end(), folders.begin(), folders.end());
  return "";
}

const char* model_name(Model m) {
  switch (m) {
    case Model::gas:
      return "gas";
    case Model::continuum:
      return "continuum";
    case Model::particles:
      return "particles";
    case Model::reduced:
      return "reduced";
  }
  return "unknown";
}

// A YAML value: the number in full precision, or null.
std::string yaml_number(const std::optional<double>& v) {
  return v && std::isfinite(*v) ? number(*v) : "null";
}

}  // namespace

void prepare_output_folder(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) {
    create_folder(dir);
    return;
  }
  if (!fs::is_directory(dir, ec)) throw OutputFolderError(dir.string() + " is not a folder");
  if (fs::is_empty(dir, ec)) return;
  const std::string refused = " nothing was removed (give another --out, or empty the folder)";
  if (!fs::exists(dir / "scene.yaml")) {
    throw OutputFolderError(dir.string() +
                            " is not empty and not an earlier pinblast run's folder (it has no "
                            "scene.yaml);" +
                            refused);
  }
  std::vector<fs::path> ours;
  const std::string foreign = foreign_entry(dir, ours);
  if (!foreign.empty()) {
    throw OutputFolderError(dir.string() + " is not an earlier pinblast run's folder: it holds " +
                            foreign + ", which pinblast did not write;" + refused);
  }
  for (const fs::path& p : ours) {
    fs::remove(p, ec);
    if (ec) throw std::runtime_error("cannot remove " + p.string() + ": " + ec.message());
  }
}

std::string format_summary_yaml(const RunSummary& sum, const Scene& scene) {
  std::string out =
      "# pinblast run: what it did. Masses in kg are for the tray's width (domain.thickness_m);\n"
      "# null: no meaning for this run.\n";
  out += "model: " + std::string(model_name(scene.model)) + "\n";
  out += "ok: " + std::string(sum.ok ? "true" : "false") + "\n";
  out += "t_s: " + number(sum.t) + "\n";
  out += "end_s: " + number(scene.time.end_s) + "\n";
  out += "steps: " + std::to_string(sum.steps) + "\n";
  out += "cells: " + std::to_string(sum.cells) + "\n";
  out += "wall_s: " + number(sum.wall_s) + "\n";
  out += "thickness_m: " + number(scene.domain.thickness_m) + "\n";
  if (sum.failure) {
    const NumericalFailure& f = *sum.failure;
    out += "failure: {t_s: " + number(f.t) + ", step: " + std::to_string(f.step) +
           ", i: " + std::to_string(f.i) + ", j: " + std::to_string(f.j) + ", field: " + f.field +
           ", value: " + yaml_number(f.value) + "}\n";
  }
  if (sum.layer) {
    const LayerSummary& L = *sum.layer;
    const auto measured = [&](double v) { return L.measured ? number(v) : std::string("null"); };
    out += "layer:\n";
    out += "  mass_initial_kg: " + number(L.mass_initial_kg) + "\n";
    out += "  mass_kg: " + number(L.mass_kg) + "\n";
    out += "  lost_kg: " + number(L.lost_kg) + "\n";
    out += "  lost_percent: " +
           yaml_number(L.mass_initial_kg > 0 ? std::optional(100.0 * L.lost_kg / L.mass_initial_kg)
                                             : std::nullopt) +
           "\n";
    out += "  plane_x_m: " + measured(L.plane_x_m) + "\n";
    out += "  transported_mass_kg_per_m: " + measured(L.transported_kg_per_m) + "\n";
    out += "  transported_mass_kg: " + measured(L.transported_kg) + "\n";
    out +=
        "  transport_rate_kg_per_s_per_m: " + yaml_number(L.transport_rate_kg_per_s_per_m) + "\n";
    out += "  solid_speed_mean_m_s: " + number(L.mean_speed_m_s) + "\n";
    out += "  solid_speed_max_m_s: " + number(L.max_speed_m_s) + "\n";
    out += "  moving: " + std::string(L.moving ? "true" : "false") + "\n";
    out += "  moving_above_mean_speed_m_s: " + number(LayerSummary::kMovingSpeed_m_s) + "\n";
    out += "  kinetic_energy_solid_j_per_m: " + number(L.kinetic_energy_solid_j_per_m) + "\n";
    out += "  kinetic_energy_solid_peak_j_per_m: " + number(L.kinetic_energy_solid_peak_j_per_m) +
           "\n";
    out += "  settled: " + std::string(L.settled ? "true" : "false") + "\n";
    out += "  settle_fraction: " + number(L.settle_fraction) + "\n";
    out += "  settle_hold_s: " + number(L.settle_hold_s) + "\n";
    out += "  cycles: " + std::to_string(L.cycles) + "\n";
    out += "  steady_rate_kg_per_s_per_m: " + yaml_number(L.steady_rate_kg_per_s_per_m) + "\n";
    out += "  steady_cycles: " + std::to_string(L.steady_cycles) + "\n";
  }
  return out;
}

void write_file_atomic(const fs::path& path, const std::string& content) {
  write_file_atomic_with(path, [&content](std::ostream& out) {
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
  });
}

void write_file_atomic_with(const fs::path& path, const std::function<void(std::ostream&)>& fill) {
  std::string tmp_name = ".";
  tmp_name += path.filename().string();
  tmp_name += ".tmp.";
  tmp_name += std::to_string(::getpid());
  const fs::path tmp = path.parent_path() / tmp_name;
  const auto fail = [&](const std::string& why) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw std::runtime_error("cannot write " + path.string() + ": " + why);
  };
  {
    errno = 0;
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
      fail(errno != 0 ? std::strerror(errno) : "cannot open temporary file " + tmp.string());
    try {
      fill(out);
    } catch (...) {
      out.close();
      std::error_code ignored;
      fs::remove(tmp, ignored);
      throw;
    }
    out.flush();
    out.close();
    if (out.fail()) fail(errno != 0 ? std::strerror(errno) : "write to temporary file failed");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) fail(ec.message());
}

OutputWriter::OutputWriter(fs::path dir, bool write_fields)
    : dir_(std::move(dir)),
      probes_(dir_ / "probes", dir_ / "probes.csv",
              "t_s,probe,p_gas_pa,T_gas_k,u_gas_m_s,v_gas_m_s,alpha_solid,u_solid_m_s,"
              "v_solid_m_s\n"),
      particles_(dir_ / "particles", dir_ / "particles.csv",
                 "t_s,id,x_m,y_m,u_m_s,v_m_s,mass_kg,radius_m\n"),
      write_fields_(write_fields) {
  create_folder(dir_ / "fields");
}

OutputWriter::FrameChunks::FrameChunks(fs::path folder, fs::path joined, std::string header)
    : folder_(std::move(folder)), joined_(std::move(joined)), header_(std::move(header)) {}

void OutputWriter::FrameChunks::set_header(std::string header) {
  if (used_) throw std::logic_error("pinblast output: a header set after the first frame");
  header_ = std::move(header);
}

void OutputWriter::FrameChunks::add(long index, const std::string& rows) {
  used_ = true;
  if (rows.empty()) return;
  if (files_.empty()) create_folder(folder_);
  const std::string name = frame_file_name(index, ".csv");
  write_file_atomic_with(folder_ / name, [&](std::ostream& out) {
    out << header_;
    out.write(rows.data(), static_cast<std::streamsize>(rows.size()));
  });
  files_.push_back(name);
}

void OutputWriter::FrameChunks::join() {
  if (!used_) return;
  // Every frame's rows after one header, streamed from the frames' files.
  write_file_atomic_with(joined_, [&](std::ostream& out) {
    out << header_;
    for (const std::string& f : files_) {
      std::ifstream in(folder_ / f, std::ios::binary);
      std::string line;
      if (!in || !std::getline(in, line))
        throw std::runtime_error("cannot read back " + (folder_ / f).string());
      if (in.peek() != std::char_traits<char>::eof()) out << in.rdbuf();
    }
  });
  std::error_code ignored;  // the joined file holds them now; a folder left behind is harmless
  if (!files_.empty()) fs::remove_all(folder_, ignored);
}

void append_particle_rows(std::string& out, double t, const ParticleColumns& p) {
  const std::size_t n = p.id.size();
  if (p.x.size() != n || p.y.size() != n || p.u.size() != n || p.v.size() != n ||
      p.mass.size() != n || p.radius.size() != n || (!p.omega.empty() && p.omega.size() != n)) {
    throw std::logic_error("pinblast output: particle columns of unequal length");
  }
  for (std::size_t k = 0; k < n; ++k) {
    append_number(out, t);
    out += ',';
    out += std::to_string(p.id[k]);
    for (const double v : {p.x[k], p.y[k], p.u[k], p.v[k], p.mass[k], p.radius[k]}) {
      require_finite(v, "particles.csv");
      out += ',';
      append_number(out, v);
    }
    if (!p.omega.empty()) {
      require_finite(p.omega[k], "particles.csv");
      out += ',';
      append_number(out, p.omega[k]);
    }
    out += '\n';
  }
}

void OutputWriter::on_frame(const Frame& frame) {
  // Everything is checked before anything is written, so a refused frame leaves the folder as it
  // was.
  require_valid_scalars(frame);
  require_valid_fields(frame);

  std::vector<std::string> names;
  names.reserve(frame.scalars.size());
  for (const NamedScalar& s : frame.scalars) names.push_back(s.name);
  const bool first = series_.empty();
  if (!first && names != series_header_) {
    const auto joined = [](const std::vector<std::string>& v) {
      std::string s;
      for (std::size_t k = 0; k < v.size(); ++k) s += (k > 0 ? "," : "") + v[k];
      return s;
    };
    throw std::logic_error("pinblast output: series.csv columns changed at t=" + number(frame.t) +
                           " from '" + joined(series_header_) + "' to '" + joined(names) + "'");
  }

  std::string series = series_;
  if (first) {
    for (std::size_t k = 0; k < names.size(); ++k) {
      if (k > 0) series += ',';
      series += names[k];
    }
    series += '\n';
  }
  for (std::size_t k = 0; k < frame.scalars.size(); ++k) {
    if (k > 0) series += ',';
    if (frame.scalars[k].value) append_number(series, *frame.scalars[k].value);
  }
  series += '\n';
  write_file_atomic(dir_ / "series.csv", series);
  series_ = std::move(series);
  if (first) series_header_ = std::move(names);

  if (write_fields_) {
    const std::string file = frame_file_name(frames_, ".vtr");
    write_file_atomic(dir_ / "fields" / file, format_vtr(frame));
    auto snapshots = snapshots_;
    snapshots.emplace_back(frame.t, file);
    write_file_atomic(dir_ / "fields" / "run.pvd", format_pvd(snapshots));
    snapshots_ = std::move(snapshots);
  }

  if (frame.particles) {
    if (frames_ == 0 && !frame.particles->omega.empty()) {
      particles_.set_header("t_s,id,x_m,y_m,u_m_s,v_m_s,mass_kg,radius_m,omega_rad_s\n");
    }
    std::string rows;
    append_particle_rows(rows, frame.t, *frame.particles);
    particles_.add(frames_, rows);
  }
  if (!probe_rows_.empty()) probes_.add(frames_, probe_rows_);
  probe_rows_.clear();
  if (frame.last) {
    particles_.join();
    probes_.join();
    write_file_atomic(dir_ / "final.csv", format_cells_csv(frame));
  }
  ++frames_;
}

void OutputWriter::on_probes(double t, const std::vector<ProbeReading>& readings) {
  for (const ProbeReading& r : readings) {
    const double values[] = {r.p_gas,       r.T_gas,   r.u_gas,  r.v_gas,
                             r.alpha_solid, r.u_solid, r.v_solid};
    for (double v : values) {
      if (!std::isfinite(v))
        throw std::logic_error("pinblast output: non-finite probe value at " + *r.name);
    }
    append_number(probe_rows_, t);
    probe_rows_ += ',';
    probe_rows_ += *r.name;
    for (double v : values) {
      probe_rows_ += ',';
      append_number(probe_rows_, v);
    }
    probe_rows_ += '\n';
  }
}

std::string format_cells_csv(const Frame& frame) {
  require_valid_fields(frame);
  const Grid& g = *frame.grid;
  std::string out = "x_m,y_m";
  for (const NamedField& f : frame.fields) {
    require_csv_name(f.name);
    out += ',';
    out += f.name;
  }
  out += '\n';
  out.reserve(out.size() + static_cast<std::size_t>(g.cells()) * (frame.fields.size() + 2) * 24);
  for (int j = 1; j <= g.ny; ++j) {
    for (int i = 1; i <= g.nx; ++i) {
      append_number(out, g.xc(i));
      out += ',';
      append_number(out, g.yc(j));
      for (const NamedField& f : frame.fields) {
        out += ',';
        append_number(out, (*f.data)(i, j));
      }
      out += '\n';
    }
  }
  return out;
}

std::string format_vtr(const Frame& frame) {
  require_valid_fields(frame);
  const Grid& g = *frame.grid;
  const std::string extent = "0 " + std::to_string(g.nx) + " 0 " + std::to_string(g.ny) + " 0 0";
  std::string out =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"RectilinearGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\">\n"
      "  <RectilinearGrid WholeExtent=\"" +
      extent +
      "\">\n"
      "    <FieldData>\n"
      "      <DataArray type=\"Float64\" Name=\"TIME\" NumberOfTuples=\"1\" format=\"ascii\">" +
      number(frame.t) +
      "</DataArray>\n"
      "    </FieldData>\n"
      "    <Piece Extent=\"" +
      extent +
      "\">\n"
      "      <CellData>\n";
  out.reserve(out.size() + static_cast<std::size_t>(g.cells()) * frame.fields.size() * 24);
  for (const NamedField& f : frame.fields) {
    out += "        <DataArray type=\"Float64\" Name=\"" + xml_escaped(f.name) +
           "\" format=\"ascii\">\n";
    // VTK numbers cells with x fastest, which is also the order of the column-major field.
    for (int j = 1; j <= g.ny; ++j) {
      out += "         ";
      for (int i = 1; i <= g.nx; ++i) {
        out += ' ';
        append_number(out, (*f.data)(i, j));
      }
      out += '\n';
    }
    out += "        </DataArray>\n";
  }
  out +=
      "      </CellData>\n"
      "      <Coordinates>\n";
  append_coordinates(out, "x", g.nx, g.dx);
  append_coordinates(out, "y", g.ny, g.dy);
  append_coordinates(out, "z", 0, 0.0);
  out +=
      "      </Coordinates>\n"
      "    </Piece>\n"
      "  </RectilinearGrid>\n"
      "</VTKFile>\n";
  return out;
}

}  // namespace pinblast
