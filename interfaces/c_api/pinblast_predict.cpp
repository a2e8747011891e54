// The C ABI over the reduced model (pinblast_predict.h): C++ objects behind opaque handles, every
// exception caught here, the error text kept per thread in a fixed buffer (no allocation).
#include "pinblast_predict.h"

#include <cstdio>
#include <cstring>
#include <exception>
#include <new>
#include <string>
#include <string_view>

#include "interfaces/reduced/calibration_file.hpp"
#include "reduced/calibration.hpp"
#include "reduced/predictor.hpp"
#include "reduced/version.hpp"

namespace r = pinblast::reduced;

struct pinblast_predictor {
  r::Calibration calibration;
  r::Model model;
};

struct pinblast_workspace {
  r::Workspace workspace;
};

namespace {

static_assert(PINBLAST_MAX_SOURCES == r::kMaxSources && PINBLAST_MAX_FIRINGS == r::kMaxFirings);

thread_local char t_error[1024] = "";

pinblast_status fail(pinblast_status st, std::string_view why) noexcept {
  const std::size_t n = std::min(why.size(), sizeof t_error - 1);
  std::memcpy(t_error, why.data(), n);
  t_error[n] = '\0';
  return st;
}

pinblast_status ok() noexcept {
  t_error[0] = '\0';
  return PINBLAST_OK;
}

// Runs `make` (which may throw), the exceptions turned into a status and its text.
template <class F>
pinblast_status guarded(F&& make) noexcept {
  try {
    return make();
  } catch (const r::CalibrationFileError& e) {
    return fail(PINBLAST_BAD_CALIBRATION, e.what());
  } catch (const std::bad_alloc&) {
    return fail(PINBLAST_OUT_OF_MEMORY, "out of memory");
  } catch (const std::exception& e) {
    return fail(PINBLAST_INTERNAL_ERROR, e.what());
  } catch (...) {
    return fail(PINBLAST_INTERNAL_ERROR, "unknown error");
  }
}

pinblast_status make_predictor(const r::Calibration& c, pinblast_predictor** out) {
  *out = new pinblast_predictor{c, r::Model(c.tray, c.coefficients, c.settings)};
  return ok();
}

}  // namespace

extern "C" {

pinblast_status pinblast_version(int* major, int* minor, int* patch) {
  if (major) *major = pinblast::kVersionMajor;
  if (minor) *minor = pinblast::kVersionMinor;
  if (patch) *patch = pinblast::kVersionPatch;
  return ok();
}

pinblast_status pinblast_predictor_from_file(const char* path, pinblast_predictor** out) {
  if (!path || !out)
    return fail(PINBLAST_NULL_ARGUMENT, "pinblast_predictor_from_file: NULL argument");
  *out = nullptr;
  return guarded([&] { return make_predictor(r::load_calibration(path), out); });
}

pinblast_status pinblast_predictor_from_buffer(const char* text, size_t length,
                                               pinblast_predictor** out) {
  if (!text || !out)
    return fail(PINBLAST_NULL_ARGUMENT, "pinblast_predictor_from_buffer: NULL argument");
  *out = nullptr;
  return guarded([&] {
    return make_predictor(r::parse_calibration(std::string(text, length), "(buffer)"), out);
  });
}

pinblast_status pinblast_predictor_destroy(pinblast_predictor* predictor) {
  delete predictor;
  return ok();
}

pinblast_status pinblast_predictor_box(const pinblast_predictor* p, double low[4], double high[4]) {
  if (!p || !low || !high)
    return fail(PINBLAST_NULL_ARGUMENT, "pinblast_predictor_box: NULL argument");
  const r::Box& b = p->calibration.box;
  const double* ranges[4] = {b.delay_s, b.pressure_pa, b.energy_j, b.layer_height_m};
  for (int k = 0; k < 4; ++k) {
    low[k] = ranges[k][0];
    high[k] = ranges[k][1];
  }
  return ok();
}

pinblast_status pinblast_workspace_create(const pinblast_predictor* p, pinblast_workspace** out) {
  if (!p || !out) return fail(PINBLAST_NULL_ARGUMENT, "pinblast_workspace_create: NULL argument");
  *out = nullptr;
  return guarded([&] {
    *out = new pinblast_workspace{r::Workspace(p->calibration.settings.cells)};
    return ok();
  });
}

pinblast_status pinblast_workspace_destroy(pinblast_workspace* workspace) {
  delete workspace;
  return ok();
}

pinblast_status pinblast_operating_defaults(pinblast_operating* op) {
  if (!op) return fail(PINBLAST_NULL_ARGUMENT, "pinblast_operating_defaults: NULL argument");
  const r::Operating d;
  *op = pinblast_operating{d.delay_s, d.pressure_pa,     d.energy_j, d.layer_height_m, nullptr,
                           0,         d.reverse ? 1 : 0, d.cycles,   d.first_fire_s};
  return ok();
}

pinblast_status pinblast_predict(const pinblast_predictor* p, pinblast_workspace* ws,
                                 const pinblast_operating* in, pinblast_prediction* out) {
  if (!p || !ws || !in || !out || (in->sources > 0 && !in->x_m))
    return fail(PINBLAST_NULL_ARGUMENT, "pinblast_predict: NULL argument");
  if (in->sources < 0 || in->sources > r::kMaxSources)
    return fail(PINBLAST_BAD_OPERATING_POINT, "pinblast_predict: sources must be 0..32");
  r::Operating op;
  op.delay_s = in->delay_s;
  op.pressure_pa = in->pressure_pa;
  op.energy_j = in->energy_j;
  op.layer_height_m = in->layer_height_m;
  op.sources = in->sources;
  for (int k = 0; k < in->sources; ++k) op.x_m[k] = in->x_m[k];
  op.reverse = in->reverse != 0;
  op.cycles = in->cycles;
  op.first_fire_s = in->first_fire_s;
  const r::Model& m = p->model;
  if (ws->workspace.cells() != m.settings().cells)
    return fail(PINBLAST_WRONG_WORKSPACE, "pinblast_predict: the workspace is another predictor's");
  if (const r::Status st = m.check(op); st != r::Status::ok)
    return fail(st == r::Status::too_many_firings ? PINBLAST_TOO_MANY_FIRINGS
                                                  : PINBLAST_BAD_OPERATING_POINT,
                r::status_text(st));
  // The refusal beyond the box's margin is pinblast predict's; its text is formatted on the heap
  // (an error path only: a point inside the margin allocates nothing).
  if (const pinblast_status st = guarded([&] {
        const std::string why = r::outside_box(p->calibration.box, op);
        return why.empty() ? PINBLAST_OK
                           : fail(PINBLAST_OUTSIDE_BOX,
                                  "box: refused, too far outside the calibration: " + why);
      });
      st != PINBLAST_OK)
    return st;
  r::Prediction pr;
  const r::Status st = m.predict(op, ws->workspace, pr);
  if (st != r::Status::ok && st != r::Status::not_settled)
    return fail(PINBLAST_INTERNAL_ERROR, r::status_text(st));
  *out = pinblast_prediction{pr.transported_mass_kg_per_m,
                             pr.transport_rate_kg_per_s_per_m,
                             pr.steady_rate_kg_per_s_per_m,
                             pr.ejection_height_m,
                             pr.lost_kg_per_m,
                             pr.layer_kg_per_m,
                             pr.airborne_kg_per_m,
                             pr.end_s,
                             pr.steps};
  if (st == r::Status::not_settled) return fail(PINBLAST_NOT_SETTLED, r::status_text(st));
  return ok();
}

pinblast_status pinblast_last_error(char* buffer, size_t size) {
  if (!buffer || size == 0) return PINBLAST_NULL_ARGUMENT;
  std::snprintf(buffer, size, "%s", t_error);
  return PINBLAST_OK;
}

}  // extern "C"
