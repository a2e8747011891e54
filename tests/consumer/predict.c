/* A plant's C program: the paper scene's transport rate from an installed calibration.
 *   cc -std=c99 predict.c $(pkg-config --cflags --libs pinblast_predict) -o predict
 *   ./predict PREFIX/share/pinblast/calibration/continuum.yaml */
#include <pinblast_predict.h>
#include <stdio.h>

static int failed(pinblast_status st) {
  char why[512];
  pinblast_last_error(why, sizeof why);
  fprintf(stderr, "predict: status %d: %s\n", (int)st, why);
  return 1;
}

int main(int argc, char** argv) {
  const double x_m[2] = {0.425, 0.575}; /* two sources 0.15 m apart */
  pinblast_predictor* model = NULL;
  pinblast_workspace* ws = NULL;
  pinblast_operating op;
  pinblast_prediction out;
  pinblast_status st;
  if (argc != 2) return fprintf(stderr, "usage: predict CALIBRATION.yaml\n"), 2;
  if ((st = pinblast_predictor_from_file(argv[1], &model)) != PINBLAST_OK) return failed(st);
  if ((st = pinblast_workspace_create(model, &ws)) != PINBLAST_OK) return failed(st);
  pinblast_operating_defaults(&op);
  op.delay_s = 0.03;
  op.pressure_pa = 5.0e5;
  op.energy_j = 40.0;
  op.layer_height_m = 0.17;
  op.x_m = x_m;
  op.sources = 2;
  st = pinblast_predict(model, ws, &op, &out); /* no allocation, bounded time */
  if (st != PINBLAST_OK && st != PINBLAST_NOT_SETTLED) return failed(st);
  printf("%.9g,%.9g\n", out.transported_mass_kg_per_m, out.transport_rate_kg_per_s_per_m);
  pinblast_workspace_destroy(ws);
  pinblast_predictor_destroy(model);
  return 0;
}
