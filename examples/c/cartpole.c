/* A MuJoCo simulation driven by a lingo controller, in C.
 *
 * Loads a model through MuJoCo's C API, compiles a lingo controller read
 * from a file against a schema read from a TOML file, and calls it at
 * every mj_step: the controller sees the cart and pole state and returns
 * the force on the cart. The pole starts tilted; the run succeeds when,
 * after the simulated time, the pole is upright and the cart back in the
 * middle of the rail.
 *
 *   cartpole cartpole.xml cartpole.toml balance.rhai [seconds] [tilt]
 *
 * Exit status: 0 success, 1 the criterion failed, 2 bad input (a model,
 * schema or program that does not load, with the reason printed). */

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mujoco/mujoco.h>

#include "lingo.h"

/* Whole file as a NUL-terminated string (caller frees); NULL on failure. */
static char *read_file(const char *path, size_t *len) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  char *text = NULL;
  if (fseek(f, 0, SEEK_END) == 0) {
    long n = ftell(f);
    if (n >= 0 && fseek(f, 0, SEEK_SET) == 0 && (text = malloc((size_t)n + 1))) {
      if (fread(text, 1, (size_t)n, f) != (size_t)n) {
        free(text);
        text = NULL;
      } else {
        text[n] = '\0';
        *len = (size_t)n;
      }
    }
  }
  fclose(f);
  return text;
}

/* Where each named input goes in the controller's flat input array. */
static int slot(const lingo_controller *c, const char *name, size_t *offset) {
  size_t width;
  char error[256];
  if (lingo_controller_input_slot(c, name, offset, &width, error, sizeof error) != LINGO_OK || width != 1) {
    fprintf(stderr, "the schema has no scalar input `%s`: %s\n", name, error);
    return 0;
  }
  return 1;
}

int main(int argc, char **argv) {
  if (argc < 4) {
    fprintf(stderr, "usage: %s MODEL.xml SCHEMA.toml CONTROLLER [seconds] [tilt]\n", argv[0]);
    return 2;
  }
  double seconds = argc > 4 ? atof(argv[4]) : 10.0;
  double tilt = argc > 5 ? atof(argv[5]) : 0.3;
  if (lingo_version() != LINGO_VERSION_HEADER) {
    fprintf(stderr, "lingo.h is for version %d but the library is %u\n", LINGO_VERSION_HEADER, lingo_version());
    return 2;
  }

  char error[4096];
  size_t schema_len, source_len;
  char *schema_text = read_file(argv[2], &schema_len);
  char *source = read_file(argv[3], &source_len);
  if (!schema_text || !source) {
    fprintf(stderr, "cannot read %s\n", schema_text ? argv[3] : argv[2]);
    return 2;
  }
  lingo_schema *schema = NULL;
  lingo_controller *controller = NULL;
  lingo_call_state *state = NULL;
  if (lingo_schema_from_toml(schema_text, &schema, error, sizeof error) != LINGO_OK) {
    fprintf(stderr, "%s: %s\n", argv[2], error);
    return 2;
  }
  lingo_status status = lingo_controller_compile(schema, source, source_len, &controller, error, sizeof error);
  if (status != LINGO_OK) {
    fprintf(stderr, "%s: %s\n%s", argv[3], lingo_status_name(status), error);
    return 2;
  }
  if (lingo_call_state_new(controller, &state, error, sizeof error) != LINGO_OK) {
    fprintf(stderr, "%s\n", error);
    return 2;
  }
  size_t at_x, at_v, at_theta, at_omega;
  if (!slot(controller, "cart_position", &at_x) || !slot(controller, "cart_velocity", &at_v) ||
      !slot(controller, "pole_angle", &at_theta) || !slot(controller, "pole_angular_velocity", &at_omega)) {
    return 2;
  }

  mjModel *m = mj_loadXML(argv[1], NULL, error, sizeof error);
  if (!m) {
    fprintf(stderr, "%s: %s\n", argv[1], error);
    return 2;
  }
  mjData *d = mj_makeData(m);
  int slider = mj_name2id(m, mjOBJ_JOINT, "slider");
  int hinge = mj_name2id(m, mjOBJ_JOINT, "hinge");
  if (slider < 0 || hinge < 0 || m->nu != 1) {
    fprintf(stderr, "%s: needs joints `slider` and `hinge` and one actuator\n", argv[1]);
    return 2;
  }
  int qx = m->jnt_qposadr[slider], qt = m->jnt_qposadr[hinge];
  int vx = m->jnt_dofadr[slider], vt = m->jnt_dofadr[hinge];
  d->qpos[qt] = tilt;
  mj_forward(m, d);

  size_t n_in = lingo_controller_input_width(controller);
  double *inputs = calloc(n_in, sizeof *inputs);
  double force = 0.0, worst = 0.0;
  long steps = lround(seconds / m->opt.timestep);
  for (long k = 0; k < steps; k++) {
    inputs[at_x] = d->qpos[qx];
    inputs[at_v] = d->qvel[vx];
    inputs[at_theta] = d->qpos[qt];
    inputs[at_omega] = d->qvel[vt];
    status = lingo_act(state, inputs, n_in, &force, 1);
    if (status != LINGO_OK) {
      fprintf(stderr, "step %ld: %s: %s\n", k, lingo_status_name(status), lingo_call_state_message(state));
      return 2;
    }
    d->ctrl[0] = force;
    mj_step(m, d);
    if (fabs(d->qpos[qt]) > worst) worst = fabs(d->qpos[qt]);
  }

  double x = d->qpos[qx], theta = d->qpos[qt];
  int ok = fabs(theta) < 0.05 && fabs(x) < 0.1 && worst < 0.8;
  printf("%s: after %.1f s the pole is at %+.4f rad (worst %.3f) and the cart at %+.4f m\n",
         ok ? "success" : "failure", d->time, theta, worst, x);

  free(inputs);
  mj_deleteData(d);
  mj_deleteModel(m);
  lingo_call_state_free(state);
  lingo_controller_free(controller);
  lingo_schema_free(schema);
  free(source);
  free(schema_text);
  return ok ? 0 : 1;
}
