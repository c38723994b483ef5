/* test_p_cantable_run - a table-bound CAN mapping as the runner's second port (hk_lcm_run with
 * cfg.extra), LCM off:
 *   - servo_fb.table (a DBC without the command) binds, but u_a is not carried: the runner
 *     refuses to start, naming the input (every input needs exactly one source);
 *   - servo_bench.table (the bench's names renamed onto the servo's) carries u_a: the same run
 *     starts, its rx feeds u_a from a BenchCmd frame (3.3 V: raw 6600 at 0.0005 V), its tx packs
 *     the feedback frames every period, and the plant steps with the value the frame carried.
 * The port here packs and unpacks through the bound map only (no socket: the SocketCAN side is
 * tests/p_can's, in the QEMU guest). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hk_test.h"

#include "hk_can_table.h"
#include "hk_lcm_run.h"
#include "plants/plants.h"

#ifndef HK_CANTABLE_SRC
#error "HK_CANTABLE_SRC: the directory of the checked-in tables"
#endif

static hk_can_table tbl;
static hk_can_map map;
static hk_system sys;
static hk_lcm_runner runner;

typedef struct fake_can {
  hk_can_map *map;
  double volts;       /* what the controller's BenchCmd frames carry */
  unsigned long rx, tx, tx_frames;
  uint8_t data[HK_CAN_MAP_MAX_FRAMES][HK_CAN_MAX_LEN];
} fake_can;

static fake_can can;

/* each period one BenchCmd frame "arrives": packed from the controller's value, unpacked by the map */
static uint32_t fake_rx(void *ctx, uint64_t step, double *in) {
  fake_can *c = ctx;
  (void)step;
  uint32_t mask = 0;
  for (int f = 0; f < c->map->nframe; f++) {
    if (c->map->frame[f].dir != HK_CAN_RX) continue;
    const hk_can_msg *m = c->map->frame[f].msg;
    double phys[HK_CAN_MAX_MSG_SIGS] = {0};
    phys[hk_can_msg_find(m, "MotorVoltage")] = c->volts;
    uint8_t frame[HK_CAN_MAX_LEN] = {0};
    hk_can_pack(m, phys, frame, NULL);
    if (hk_can_map_rx(c->map, f, frame, m->len, in, &mask, NULL) > 0) c->rx++;
  }
  return mask;
}

static void fake_tx(void *ctx, uint64_t step, const double *out, uint32_t n) {
  fake_can *c = ctx;
  (void)step;
  (void)n;
  for (int f = 0; f < c->map->nframe; f++)
    if (c->map->frame[f].dir == HK_CAN_TX) {
      hk_can_map_tx(c->map, f, out, c->data[f], NULL);
      c->tx_frames++;
    }
  c->tx++;
}

static void setup(const char *table, hk_px_port *port, hk_lcm_run_config *cfg) {
  const hk_plant *p = hk_plant_find("servo");
  assert_non_null(p);
  assert_int_equal(hk_plant_setup(p, &sys, p->method, p->h, NULL, HK_GUARD_STOP), HK_OK);
  char path[512];
  snprintf(path, sizeof path, "%s/%s", HK_CANTABLE_SRC, table);
  hk_msg msg = {{0}};
  if (hk_can_table_load(&tbl, path, &msg) != HK_OK) fail_msg("%s", msg.text);
  if (hk_can_table_bind(&tbl, &map, &sys, "servo", &msg) != HK_OK) fail_msg("%s", msg.text);
  printf("%s\n", msg.text);
  memset(&can, 0, sizeof can);
  can.map = &map;
  can.volts = 3.3;
  memset(port, 0, sizeof *port);
  port->name = "CAN (table)";
  port->ctx = &can;
  port->inputs = hk_can_map_inputs(&map);
  port->rx = fake_rx;
  port->tx = fake_tx;
  hk_lcm_run_config_default(cfg);
  cfg->plant = "servo";
  cfg->method = hk_method_name(p->method);
  cfg->lcm = 0;
  cfg->extra = port;
  cfg->start_timeout = 0;
  cfg->px.pace = HK_PX_AFAP;
  cfg->px.periods = 20;
  cfg->px.rt_priority = 0;
  cfg->px.lock_memory = 0;
  cfg->px.dma_latency = 0;
}

static void test_uncarried_refused(void **st) {
  (void)st;
  hk_px_port port;
  hk_lcm_run_config cfg;
  setup("servo_fb.table", &port, &cfg);
  assert_int_equal(port.inputs, 0);
  hk_status s = hk_lcm_run(&runner, &sys, &cfg);
  printf("runner: %s: %s\n", hk_status_name(s), runner.msg.text);
  assert_int_equal(s, HK_EINVAL);
  assert_non_null(strstr(runner.msg.text, "input u_a has no source"));
  assert_non_null(strstr(runner.msg.text, "LCM is off"));
  assert_int_equal(can.rx + can.tx, 0);
}

static void test_carried_runs(void **st) {
  (void)st;
  hk_px_port port;
  hk_lcm_run_config cfg;
  setup("servo_bench.table", &port, &cfg);
  int e = hk_sys_find_input(&sys, "u_a");
  assert_int_equal(port.inputs, UINT32_C(1) << e);
  hk_status s = hk_lcm_run(&runner, &sys, &cfg);
  if (s != HK_OK) fail_msg("runner: %s: %s", hk_status_name(s), runner.msg.text);
  printf("runner: %lu periods, %lu rx, %lu tx calls (%lu frames packed), u_a = %.17g\n",
         (unsigned long)runner.ex.st.periods, can.rx, can.tx, can.tx_frames, runner.in[e]);
  assert_int_equal(runner.ex.st.periods, 20);
  assert_true(can.rx >= 20);
  assert_true(can.tx >= 20);
  assert_true(fabs(runner.in[e] - 3.3) < 1e-12);
  assert_true(sys.n > 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_uncarried_refused), cmocka_unit_test(test_carried_runs)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
