/* The C ABI's contract, from C: every misuse and every bad program comes
 * back as a status with a message, and the handles keep working after.
 * Prints one line per check and exits non-zero on the first failure. */

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lingo.h"

static int failures = 0;

#define CHECK(cond, ...)                  \
  do {                                    \
    if (cond) {                           \
      printf("ok: " __VA_ARGS__);         \
    } else {                              \
      printf("FAILED: " __VA_ARGS__);     \
      failures++;                         \
    }                                     \
    printf("\n");                         \
  } while (0)

static const char *REACH =
    "fn controller(gripper_position, target_position) {\n"
    "    clip(target_position - gripper_position, -0.05, 0.05)\n"
    "}\n";

static const lingo_controller *shared;

/* Each thread its own call state on one shared controller. */
static void *run_thread(void *arg) {
  double *result = arg;
  lingo_call_state *state = NULL;
  if (lingo_call_state_new(shared, &state, NULL, 0) != LINGO_OK) return NULL;
  size_t n = lingo_controller_input_width(shared);
  double inputs[9] = {0};
  double out[3];
  for (int k = 0; k < 10000; k++) {
    inputs[6] = 0.001 * (k % 100); /* target x */
    if (lingo_act(state, inputs, n, out, 3) != LINGO_OK) break;
    result[0] += out[0];
  }
  lingo_call_state_free(state);
  return NULL;
}

int main(void) {
  char error[2048];
  lingo_status s;

  CHECK(lingo_version() == LINGO_VERSION_HEADER, "the library is the header's version (%u)", lingo_version());
  CHECK(strcmp(lingo_status_name(LINGO_ERROR_WIDTH), "LINGO_ERROR_WIDTH") == 0 &&
            strcmp(lingo_status_name(999), "LINGO_UNKNOWN_STATUS") == 0,
        "status names");

  /* Schemas. */
  lingo_schema *schema = (lingo_schema *)1;
  s = lingo_schema_bundled("no-such-robot", &schema, error, sizeof error);
  CHECK(s == LINGO_ERROR_SCHEMA && schema == NULL && strstr(error, "panda-reach"),
        "an unknown schema is LINGO_ERROR_SCHEMA, names the known ones, and clears out: %s", error);
  s = lingo_schema_bundled(NULL, &schema, error, sizeof error);
  CHECK(s == LINGO_ERROR_NULL, "a NULL name is LINGO_ERROR_NULL: %s", error);
  s = lingo_schema_bundled("panda-reach", NULL, error, sizeof error);
  CHECK(s == LINGO_ERROR_NULL, "a NULL out-pointer is LINGO_ERROR_NULL");
  s = lingo_schema_from_toml("name = \"x\"\nkind = \"spaceship\"\n", &schema, error, sizeof error);
  CHECK(s == LINGO_ERROR_SCHEMA && schema == NULL, "bad schema TOML is LINGO_ERROR_SCHEMA: %s", error);
  s = lingo_schema_from_toml("\xff\xfe", &schema, error, sizeof error);
  CHECK(s == LINGO_ERROR_ARGUMENT, "non-UTF-8 text is LINGO_ERROR_ARGUMENT: %s", error);
  char tiny[8];
  s = lingo_schema_bundled("no-such-robot", &schema, tiny, sizeof tiny);
  CHECK(s == LINGO_ERROR_SCHEMA && strlen(tiny) == 7, "a message is truncated to the buffer (\"%s\")", tiny);
  s = lingo_schema_bundled("no-such-robot", &schema, NULL, 0);
  CHECK(s == LINGO_ERROR_SCHEMA, "a NULL error buffer is allowed");
  s = lingo_schema_bundled("panda-reach", &schema, error, sizeof error);
  CHECK(s == LINGO_OK && strcmp(lingo_schema_name(schema), "panda-reach") == 0 && lingo_schema_is_controller(schema),
        "a bundled schema by name");

  /* Checking. */
  lingo_check *check = NULL;
  const char *bad = "fn controller(gripper_position, target_position) {\n    let d = target_position - gripper_position\n    None\n}\n";
  s = lingo_check_program(schema, bad, strlen(bad), &check, error, sizeof error);
  CHECK(s == LINGO_OK && !lingo_check_ok(check) && lingo_check_error_count(check) > 0,
        "a bad program checks as invalid (%zu errors)", lingo_check_error_count(check));
  CHECK(strstr(lingo_check_json(check), "\"code\":\"E") != NULL, "the check has JSON diagnostics with codes");
  CHECK(strstr(lingo_check_rendered(check), "error[E") != NULL, "and rendered ones:\n%s", lingo_check_rendered(check));
  lingo_check_free(check);
  const char *answer = "Here is the controller:\n```rhai\nfn controller(gripper_position, target_position) {\n    target_position - gripper_position\n}\n```\n";
  s = lingo_check_program(schema, answer, strlen(answer), &check, error, sizeof error);
  CHECK(s == LINGO_OK && lingo_check_ok(check) && lingo_check_op_bound(check) > 0,
        "a raw LLM answer in Markdown checks as on the CLI (bound %llu)", (unsigned long long)lingo_check_op_bound(check));
  lingo_check_free(check);
  lingo_check_free(NULL);
  CHECK(!lingo_check_ok(NULL) && lingo_check_json(NULL) == NULL, "NULL checks are invalid, not a crash");

  /* Compiling. */
  lingo_controller *c = (lingo_controller *)1;
  s = lingo_controller_compile(schema, bad, strlen(bad), &c, error, sizeof error);
  CHECK(s == LINGO_ERROR_CHECK && c == NULL && strstr(error, "error[E"), "compiling a bad program is LINGO_ERROR_CHECK with diagnostics");
  lingo_schema *reward_schema = NULL;
  lingo_schema_bundled("manipulator-reward", &reward_schema, NULL, 0);
  s = lingo_controller_compile(reward_schema, REACH, strlen(REACH), &c, error, sizeof error);
  CHECK(s == LINGO_ERROR_KIND, "a controller of a reward schema is LINGO_ERROR_KIND: %s", error);
  s = lingo_controller_compile(schema, REACH, strlen(REACH), &c, error, sizeof error);
  CHECK(s == LINGO_OK && lingo_controller_output_width(c) == 3 && lingo_controller_input_width(c) == 9,
        "a controller compiles (%zu inputs, %zu outputs)", lingo_controller_input_width(c), lingo_controller_output_width(c));
  size_t offset = 0, width = 0;
  s = lingo_controller_input_slot(c, "target_position", &offset, &width, error, sizeof error);
  CHECK(s == LINGO_OK && offset == 6 && width == 3, "input slots by name");
  s = lingo_controller_input_slot(c, "nope", &offset, &width, error, sizeof error);
  CHECK(s == LINGO_ERROR_ARGUMENT, "an unknown input is LINGO_ERROR_ARGUMENT: %s", error);
  CHECK(lingo_controller_input_name(c, 99) == NULL, "an input index out of range is NULL");

  /* Acting. */
  lingo_call_state *state = NULL;
  s = lingo_call_state_new(c, &state, error, sizeof error);
  double in[9] = {0, 0, 0.1, 0, 0, 0, 0.1, 0, 0.1};
  double out[3];
  s = lingo_act(state, in, 9, out, 3);
  CHECK(s == LINGO_OK && out[0] == 0.05 && out[2] == 0.0, "act: [%g %g %g]", out[0], out[1], out[2]);
  s = lingo_act(state, in, 8, out, 3);
  CHECK(s == LINGO_ERROR_WIDTH, "too few inputs is LINGO_ERROR_WIDTH: %s", lingo_call_state_message(state));
  s = lingo_act(state, in, 9, out, 4);
  CHECK(s == LINGO_ERROR_WIDTH, "a wrong output width is LINGO_ERROR_WIDTH");
  s = lingo_act(state, NULL, 9, out, 3);
  CHECK(s == LINGO_ERROR_NULL, "NULL inputs are LINGO_ERROR_NULL");
  s = lingo_act(NULL, in, 9, out, 3);
  CHECK(s == LINGO_ERROR_NULL, "a NULL state is LINGO_ERROR_NULL");
  s = lingo_act(state, in, 9, out, 3);
  CHECK(s == LINGO_OK, "the state still works after errors");
  lingo_call_state_free(state);

  const char *nan = "fn controller(gripper_position) { sqrt(gripper_position - [1.0, 1.0, 1.0]) }\n";
  lingo_controller *nan_c = NULL;
  s = lingo_controller_compile(schema, nan, strlen(nan), &nan_c, error, sizeof error);
  lingo_call_state_new(nan_c, &state, NULL, 0);
  s = lingo_act(state, in, 9, out, 3);
  CHECK(s == LINGO_ERROR_NON_FINITE, "a NaN output is LINGO_ERROR_NON_FINITE: %s", lingo_call_state_message(state));
  lingo_call_state_free(state);
  lingo_controller_free(nan_c);

  /* One controller, two threads, a state each. */
  shared = c;
  double sums[2] = {0, 0};
  pthread_t threads[2];
  for (int i = 0; i < 2; i++) pthread_create(&threads[i], NULL, run_thread, &sums[i]);
  for (int i = 0; i < 2; i++) pthread_join(threads[i], NULL);
  CHECK(sums[0] == sums[1] && sums[0] > 0, "two threads on one controller agree (%g)", sums[0]);
  lingo_controller_free(c);
  lingo_controller_free(NULL);

  /* Reward programs. */
  const char *lift = "reset_reward();\nset_l2_distance_reward(\"palm\", \"apple\");\nexecute_plan(2);\n"
                     "set_obj_z_position_reward(\"apple\", 0.5);\nexecute_plan(4);\n";
  lingo_reward *reward = NULL;
  s = lingo_reward_compile(schema, lift, strlen(lift), &reward, error, sizeof error);
  CHECK(s == LINGO_ERROR_KIND, "a reward program of a controller schema is LINGO_ERROR_KIND");
  s = lingo_reward_compile(reward_schema, lift, strlen(lift), &reward, error, sizeof error);
  CHECK(s == LINGO_OK, "a reward program compiles: %s", error);
  lingo_plans *plans = NULL;
  s = lingo_reward_run(reward, &plans, error, sizeof error);
  CHECK(s == LINGO_OK && lingo_plans_count(plans) == 2 && lingo_plan_duration(plans, 1) == 4.0,
        "it runs into %zu plans", lingo_plans_count(plans));
  CHECK(strcmp(lingo_term_function(plans, 0, 0), "set_l2_distance_reward") == 0, "plan 1 term 1 is %s", lingo_term_function(plans, 0, 0));
  int found = 0;
  size_t lift_term = 0;
  while (lift_term < lingo_plan_term_count(plans, 1) &&
         strcmp(lingo_term_function(plans, 1, lift_term), "set_obj_z_position_reward") != 0)
    lift_term++;
  for (size_t a = 0; a < lingo_term_arg_count(plans, 1, lift_term); a++) {
    lingo_arg arg;
    if (lingo_term_arg(plans, 1, lift_term, a, &arg) != LINGO_OK) break;
    if (arg.kind == LINGO_ARG_NAME && strcmp(arg.entity, "apple") == 0) found++;
    if ((arg.kind == LINGO_ARG_NUMBER || arg.kind == LINGO_ARG_INT) && arg.number == 0.5) found++;
  }
  CHECK(found == 2, "its arguments walk from C (the apple, at 0.5 m)");
  lingo_arg arg;
  CHECK(lingo_term_arg(plans, 9, 0, 0, &arg) == LINGO_ERROR_ARGUMENT && isnan(lingo_plan_duration(plans, 9)),
        "indices out of range are errors, not reads past the end");
  CHECK(strstr(lingo_plans_json(plans), "set_obj_z_position_reward") != NULL, "the plans as JSON");
  lingo_plans_free(plans);
  const char *too_long = "for i in 0..100 { execute_plan(10); }\n";
  s = lingo_reward_compile(reward_schema, too_long, strlen(too_long), &reward, error, sizeof error);
  if (s == LINGO_OK) { /* refused when run, if the checker let it through */
    s = lingo_reward_run(reward, &plans, error, sizeof error);
    lingo_reward_free(reward);
  }
  CHECK(s == LINGO_ERROR_PLAN || s == LINGO_ERROR_CHECK, "a program over its plan limits is refused: %s", error);
  lingo_reward_free(NULL);
  lingo_plans_free(NULL);

  lingo_schema_free(reward_schema);
  lingo_schema_free(schema);
  lingo_schema_free(NULL);
  if (failures) printf("%d check(s) failed\n", failures);
  return failures ? 1 : 0;
}
