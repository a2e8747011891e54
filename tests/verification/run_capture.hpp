// A RunObserver for tests: keeps what a run showed so assertions can look at it after run_scene has
// returned. A Frame points into the solver's own memory, which is gone (or overwritten) by then, so
// everything is copied.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sim/core/frame.hpp"
#include "sim/core/grid.hpp"
#include "sim/core/scene.hpp"
#include "sim/run.hpp"

namespace pinblast::verification {

class RunCapture : public RunObserver {
 public:
  void on_frame(const Frame& frame) override {
    ++frames_;
    if (frame.last) ++last_frames_;
    t_ = frame.t;
    step_ = frame.step;
    dt_ = frame.dt;
    last_ = frame.last;
    rows_.push_back(frame.scalars);
    if (frame.grid != nullptr) {
      grid_ = *frame.grid;
      has_grid_ = true;
    }
    fields_.clear();
    for (const NamedField& f : frame.fields) {
      if (f.data == nullptr)
        throw std::logic_error("RunCapture: field '" + f.name + "' has no data");
      fields_.emplace_back(f.name, *f.data);
    }
  }

  void on_step(double /*t*/, long /*step*/, double /*dt*/) override { ++steps_; }

  // Of the most recent frame.
  [[nodiscard]] const Field& field(std::string_view name) const {
    for (const auto& [n, data] : fields_) {
      if (n == name) return data;
    }
    throw std::out_of_range("RunCapture: the last frame has no field '" + std::string(name) + "'");
  }
  [[nodiscard]] const std::vector<std::pair<std::string, Field>>& fields() const { return fields_; }
  [[nodiscard]] double t() const { return t_; }
  [[nodiscard]] long step() const { return step_; }
  [[nodiscard]] double dt() const { return dt_; }
  [[nodiscard]] bool last() const { return last_; }

  [[nodiscard]] const Grid& grid() const {
    if (!has_grid_) throw std::logic_error("RunCapture: no frame carried a grid");
    return grid_;
  }

  // One row per frame, in the order received, as series.csv would hold them.
  [[nodiscard]] const std::vector<std::vector<NamedScalar>>& rows() const { return rows_; }
  [[nodiscard]] double scalar(std::size_t row, std::string_view name) const {
    if (row >= rows_.size())
      throw std::out_of_range("RunCapture: no scalar row " + std::to_string(row));
    for (const NamedScalar& s : rows_[row]) {
      if (s.name == name && s.value) return *s.value;
      if (s.name == name)
        throw std::out_of_range("RunCapture: row " + std::to_string(row) + " has '" +
                                std::string(name) + "' empty");
    }
    throw std::out_of_range("RunCapture: row " + std::to_string(row) + " has no scalar '" +
                            std::string(name) + "'");
  }
  [[nodiscard]] double first_scalar(std::string_view name) const { return scalar(0, name); }
  [[nodiscard]] double last_scalar(std::string_view name) const {
    if (rows_.empty()) throw std::out_of_range("RunCapture: no frames");
    return scalar(rows_.size() - 1, name);
  }

  [[nodiscard]] int frames() const { return frames_; }
  [[nodiscard]] int frames_marked_last() const { return last_frames_; }
  [[nodiscard]] long steps_reported() const { return steps_; }

 private:
  std::vector<std::pair<std::string, Field>> fields_;
  std::vector<std::vector<NamedScalar>> rows_;
  Grid grid_;
  bool has_grid_ = false;
  double t_ = 0.0;
  long step_ = 0;
  double dt_ = 0.0;
  bool last_ = false;
  int frames_ = 0;
  int last_frames_ = 0;
  long steps_ = 0;
};

// A whole run's summary and its final row's transported mass (kg/m) and settled flag.
struct SettledRun {
  RunSummary sum;
  double transported = 0.0;
  double settled_flag = 0.0;
};

inline SettledRun run_settled(const Scene& scene) {
  RunCapture cap;
  SettledRun s;
  s.sum = run_scene(scene, cap);
  s.transported = cap.last_scalar("transported_mass_kg_per_m");
  s.settled_flag = cap.last_scalar("settled");
  return s;
}

}  // namespace pinblast::verification
