#include "sim/continuum/lagrange_stage.hpp"

#include <array>
#include <cstddef>

#include "sim/core/kernels.hpp"

namespace pinblast {

void solid_fluxes(const Grid& g, const SolidState& ss, double dt, FaceInterpolation interp,
                  bool track_h, bool track_T, TwoFluidWork& w, int threads) {
  auto fluxes = [&]<bool L>() {
    auto run = [&]<std::size_t N>(std::array<const double*, N> q) {
      std::array<double*, N> fx, fy;
      for (std::size_t k = 0; k < N; ++k) {
        fx[k] = w.fs_x[k].data();
        fy[k] = w.fs_y[k].data();
      }
      const double *uf = w.uf2.data(), *vf = w.vf2.data();
      transport_fluxes<L, N>(
          g, ss.alpha.data(), q, [uf](int k, int) { return uf[k]; },
          [vf](int k, int) { return vf[k]; }, dt, w.fa_x.data(), fx, w.fa_y.data(), fy, threads);
    };
    const double *u = w.u2.data(), *v = w.v2.data(), *hx = w.hx.data(), *hy = w.hy.data();
    const double* T = ss.T.data();
    if (track_h && track_T) {
      run(std::array<const double*, 5>{u, v, hx, hy, T});
    } else if (track_h) {
      run(std::array<const double*, 4>{u, v, hx, hy});
    } else if (track_T) {
      run(std::array<const double*, 3>{u, v, T});
    } else {
      run(std::array<const double*, 2>{u, v});
    }
  };
  if (interp == FaceInterpolation::minmod) {
    fluxes.template operator()<true>();
  } else {
    fluxes.template operator()<false>();
  }
}

void gas_fluxes(const Grid& g, const GasState& gs, double dt, FaceInterpolation interp,
                TwoFluidWork& w, int threads) {
  auto fluxes = [&]<bool L>() {
    const double *ui = w.ui1.data(), *vi = w.vi1.data();
    transport_fluxes<L, 3>(
        g, gs.rho.data(), {w.u1.data(), w.v1.data(), w.E1.data()},
        [ui](int k, int) { return ui[k]; }, [vi](int k, int) { return vi[k]; }, dt, w.fm_x.data(),
        {w.fg_x[0].data(), w.fg_x[1].data(), w.fg_x[2].data()}, w.fm_y.data(),
        {w.fg_y[0].data(), w.fg_y[1].data(), w.fg_y[2].data()}, threads);
  };
  if (interp == FaceInterpolation::minmod) {
    fluxes.template operator()<true>();
  } else {
    fluxes.template operator()<false>();
  }
}

}  // namespace pinblast
