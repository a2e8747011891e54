/* pinblast's reduced transport predictor for C (C99 and later, and C++): the one header of
 * libpinblast_predict (pkg-config --cflags --libs pinblast_predict). docs/embedding.md shows a
 * whole program; docs/reduced-model.md derives the model.
 *
 * Life cycle: create a predictor from a calibration (a file, or its YAML text in memory), create a
 * workspace for it, predict any number of times, destroy both.
 *
 * Errors: every function returns a pinblast_status, PINBLAST_OK (0) on success. On any other
 * status pinblast_last_error() gives the reason as text (for a calibration: FILE:LINE:COL: key:
 * why). No C++ exception crosses this interface.
 *
 * Threads: a predictor is read-only after its creation and may be shared by any number of threads;
 * a workspace belongs to one thread at a time (one workspace per thread). The last error is kept
 * per thread. Destroying a predictor while another thread predicts with it is the caller's error.
 *
 * Real time: pinblast_predict() makes no heap allocation when it returns PINBLAST_OK or
 * PINBLAST_NOT_SETTLED (creating a predictor or a workspace does allocate, once), is
 * deterministic, and is bounded in time by the calibration's settings.max_steps slump steps.
 */
#ifndef PINBLAST_PREDICT_H
#define PINBLAST_PREDICT_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum pinblast_status {
  PINBLAST_OK = 0,
  PINBLAST_NOT_SETTLED = 1,         /* values given, read when settings.max_settle_s or
                                       max_steps ran out before the layer settled */
  PINBLAST_NULL_ARGUMENT = 2,       /* a required pointer was NULL */
  PINBLAST_BAD_CALIBRATION = 3,     /* the file cannot be read, or its text is not a valid
                                       calibration of this version */
  PINBLAST_BAD_OPERATING_POINT = 4, /* a value outside what the model takes */
  PINBLAST_TOO_MANY_FIRINGS = 5,    /* sources x cycles beyond PINBLAST_MAX_FIRINGS */
  PINBLAST_OUTSIDE_BOX = 6,         /* further outside the calibration's box than its margin
                                       (half the box's width in any parameter) */
  PINBLAST_WRONG_WORKSPACE = 7,     /* a workspace made for another predictor's cell count */
  PINBLAST_OUT_OF_MEMORY = 8,
  PINBLAST_INTERNAL_ERROR = 9
} pinblast_status;

#define PINBLAST_MAX_SOURCES 32
#define PINBLAST_MAX_FIRINGS 1024

typedef struct pinblast_predictor pinblast_predictor; /* a calibrated model, read-only */
typedef struct pinblast_workspace pinblast_workspace; /* one thread's scratch space */

/* One operating point (SI units). pinblast_operating_defaults() fills the seed's paper scene
 * without its sources. */
typedef struct pinblast_operating {
  double delay_s;        /* between successive firings */
  double pressure_pa;    /* charge pressure */
  double energy_j;       /* charge energy, each source */
  double layer_height_m; /* the layer's poured height */
  const double* x_m;     /* the sources' positions along the tray, in increasing x (the
                            scene's sources.x_m) */
  int sources;           /* how many x_m holds, 0..PINBLAST_MAX_SOURCES */
  int reverse;           /* 0: fired in increasing x; 1: in decreasing x */
  int cycles;            /* 1: one firing per source; > 1: the sequence repeated */
  double first_fire_s;   /* when the first source fires */
} pinblast_operating;

typedef struct pinblast_prediction {
  double transported_mass_kg_per_m;     /* across the plane midway between the first two */
  double transport_rate_kg_per_s_per_m; /* transported / delay; NaN below 2 sources or for
                                           cycles > 1 */
  double steady_rate_kg_per_s_per_m;    /* cycles > 1: whole cycles after the first; else NaN */
  double ejection_height_m;             /* the highest launch */
  double lost_kg_per_m;                 /* landed beyond an open end */
  double layer_kg_per_m;                /* on the tray when read */
  double airborne_kg_per_m;             /* thrown and not yet landed when read */
  double end_s;                         /* when read */
  long steps;                           /* slump steps taken */
} pinblast_prediction;

/* The library's version (the project's MAJOR.MINOR.PATCH); any pointer may be NULL. */
pinblast_status pinblast_version(int* major, int* minor, int* patch);

/* A predictor from a calibration file (YAML, as `pinblast calibrate` writes it). */
pinblast_status pinblast_predictor_from_file(const char* path, pinblast_predictor** out);
/* The same from the file's text in memory: `length` bytes at `text` (need not end in '\0'). */
pinblast_status pinblast_predictor_from_buffer(const char* text, size_t length,
                                               pinblast_predictor** out);
/* NULL is accepted (nothing to do). */
pinblast_status pinblast_predictor_destroy(pinblast_predictor* predictor);

/* The calibration's box: [low, high] of each parameter, into `low` and `high`, each 4 doubles:
 * delay_s, pressure_pa, energy_j, layer_height_m. */
pinblast_status pinblast_predictor_box(const pinblast_predictor* predictor, double low[4],
                                       double high[4]);

/* Scratch space for the predictor's cells; one per thread. */
pinblast_status pinblast_workspace_create(const pinblast_predictor* predictor,
                                          pinblast_workspace** out);
pinblast_status pinblast_workspace_destroy(pinblast_workspace* workspace);

pinblast_status pinblast_operating_defaults(pinblast_operating* op);

/* The prediction for one operating point, into *out. PINBLAST_OK and PINBLAST_NOT_SETTLED fill
 * *out; any other status leaves it untouched. */
pinblast_status pinblast_predict(const pinblast_predictor* predictor, pinblast_workspace* workspace,
                                 const pinblast_operating* op, pinblast_prediction* out);

/* The calling thread's last error as text, '\0'-terminated, truncated to `size` bytes ("" when
 * none). Returns PINBLAST_NULL_ARGUMENT for a NULL buffer or a size of 0. */
pinblast_status pinblast_last_error(char* buffer, size_t size);

#ifdef __cplusplus
}
#endif

#endif /* PINBLAST_PREDICT_H */
