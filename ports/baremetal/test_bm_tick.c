/* test_bm_tick.c - the SysTick hook (hk_baremetal.h): a plant stepped from the interrupt, one
 * hk_sys_step per tick, ends where the same plant stepped directly ends, bit for bit; the tick
 * stops after max_steps, counts overruns, and stops at once on a failed step with that step's
 * status. Also prints a step's cost in instructions (exact under qemu-run.sh's -icount).
 * Builds: double, float, fixed; bare-metal targets only. */
#include <stdio.h>
#include <string.h>

#include "hk_test.h"
#include "hk_baremetal.h"
#include "hk_plant.h"
#include "plants/plants.h"
#include "plants/servo4.h"

static hk_system ticked, direct;

/* SysTick as a free-running counter (no interrupt): 40 ns per count on MPS2 */
#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)

static void run_ticked(uint32_t reload, uint32_t n) {
  assert_int_equal(hk_bm_tick_start(&ticked, reload, n), HK_OK);
  while (hk_bm_tick_running()) hk_bm_wait();
}

static void check_same(const hk_system *a, const hk_system *b) {
  assert_true(a->n == b->n);
  assert_memory_equal(a->X, b->X, sizeof(hk_acc) * (size_t)a->nx);
  assert_memory_equal(a->x, b->x, sizeof(hk_real) * (size_t)a->nx);
}

/* servo4 at its own rate, 10 kHz (h = 1e-4), with a voltage step half way */
static void test_servo4_ticked_equals_direct(void **state) {
  (void)state;
  const uint32_t n = 2000;
  assert_int_equal(hk_plant_setup(&hk_plant_servo4, &ticked, HK_RK4, 1e-4, NULL, HK_GUARD_STOP), HK_OK);
  assert_int_equal(hk_plant_setup(&hk_plant_servo4, &direct, HK_RK4, 1e-4, NULL, HK_GUARD_STOP), HK_OK);
  const uint32_t reload = HK_BM_RELOAD(1e-4, HK_BM_CPU_HZ);
  assert_int_equal(reload, 2499);
  int u = hk_sys_find_input(&ticked, "u_a");
  run_ticked(reload, n / 2);
  assert_int_equal(hk_bm_tick_steps(), n / 2);
  uint32_t overruns = hk_bm_tick_overruns();
  hk_sys_set_input(&ticked, u, HK_R(-6));
  run_ticked(reload, n / 2);
  overruns += hk_bm_tick_overruns();
  assert_int_equal(hk_bm_tick_steps(), n / 2);
  assert_int_equal(hk_bm_tick_status(), HK_OK);
  assert_true(ticked.n == n && ticked.st.steps == n);
  for (uint32_t i = 0; i < n; i++) {
    if (i == n / 2) hk_sys_set_input(&direct, u, HK_R(-6));
    assert_int_equal(hk_sys_step(&direct), HK_OK);
  }
  check_same(&ticked, &direct);
  assert_true(hk_to_double(hk_sys_state(&ticked, 1)) > 1e-2); /* the motor turns (w_m per-unit of 240 rad/s) */
  print_message("  servo4 rk4: %lu ticks at 10 kHz, %lu overruns, w_m = %.9g rad/s\n", (unsigned long)n,
                (unsigned long)overruns, 240.0 * hk_to_double(hk_sys_state(&ticked, 1)));
}

/* every method msd supports in this build, ticked against direct */
static void test_msd_every_method(void **state) {
  (void)state;
  const uint32_t n = 300;
  int runs = 0;
  for (int m = 0; m < HK_METHOD_COUNT; m++) {
    if (!(hk_plant_methods(&hk_plant_msd) & HK_M(m))) continue;
    assert_int_equal(hk_plant_setup(&hk_plant_msd, &ticked, (hk_method)m, 1e-3, NULL, HK_GUARD_STOP), HK_OK);
    assert_int_equal(hk_plant_setup(&hk_plant_msd, &direct, (hk_method)m, 1e-3, NULL, HK_GUARD_STOP), HK_OK);
    run_ticked(HK_BM_RELOAD(1e-3, HK_BM_CPU_HZ), n);
    assert_int_equal(hk_bm_tick_steps(), n);
    for (uint32_t i = 0; i < n; i++) assert_int_equal(hk_sys_step(&direct), HK_OK);
    check_same(&ticked, &direct);
    runs++;
  }
  assert_true(runs >= 5);
}

/* SysTick counts (40 ns each) that `steps` direct steps of s take */
static uint32_t step_counts(hk_system *s, int steps) {
  SYST_CSR = 0;
  SYST_RVR = 0xFFFFFFu;
  SYST_CVR = 0;
  SYST_CSR = 5u; /* processor clock, no interrupt */
  uint32_t t0 = SYST_CVR;
  for (int i = 0; i < steps; i++) hk_sys_step(s);
  uint32_t t1 = SYST_CVR;
  SYST_CSR = 0;
  return (t0 - t1) & 0xFFFFFFu;
}

/* a period shorter than the step: every tick but the last finds the next one pending */
static void test_overruns_counted(void **state) {
  (void)state;
  assert_int_equal(hk_plant_setup(&hk_plant_servo4, &ticked, HK_RK4, 1e-4, NULL, HK_GUARD_STOP), HK_OK);
  uint32_t per_step = step_counts(&ticked, 10) / 10;
  /* qemu-run.sh runs with -icount, so SysTick follows the instructions; if it does not, the
   * emulator is misconfigured and this test says so rather than skipping */
  if (per_step < 8) fail_msg("a step takes %lu SysTick counts: SysTick does not count instructions", (unsigned long)per_step);
  run_ticked(per_step / 4, 20);
  assert_int_equal(hk_bm_tick_steps(), 20);
  assert_true(hk_bm_tick_overruns() >= 10);
  print_message("  period a quarter of a step: %lu overruns in 20 ticks\n",
                (unsigned long)hk_bm_tick_overruns());
}

/* a failed step stops the tick with its status: a system that was never finalized */
static void test_failed_step_stops(void **state) {
  (void)state;
  hk_sys_clear(&ticked);
  assert_int_equal(hk_bm_tick_start(&ticked, 999, 0), HK_OK);
  while (hk_bm_tick_running()) hk_bm_wait();
  assert_int_equal(hk_bm_tick_steps(), 1);
  assert_int_equal(hk_bm_tick_status(), HK_ESTATE);
  assert_int_equal(hk_bm_tick_start(NULL, 999, 0), HK_EINVAL);
  assert_int_equal(hk_bm_tick_start(&ticked, 0, 0), HK_EINVAL);
  assert_int_equal(hk_bm_tick_start(&ticked, 1u << 24, 0), HK_EINVAL);
}

/* informational: instructions per step of servo4 (rk4) and msd (rk4), counted by SysTick */
static void test_step_cost(void **state) {
  (void)state;
  const hk_plant *plants[2] = {&hk_plant_servo4, &hk_plant_msd};
  for (int k = 0; k < 2; k++) {
    assert_int_equal(hk_plant_setup(plants[k], &direct, HK_RK4, plants[k]->h, NULL, HK_GUARD_STOP), HK_OK);
    const int steps = 200;
    uint32_t counts = step_counts(&direct, steps);
    /* 25 MHz SysTick, 1 ns per instruction: 40 instructions per count */
    print_message("  step cost %s %s rk4: about %lu instructions\n", HK_SCALAR_NAME, plants[k]->name,
                  (unsigned long)(counts * 40u / (uint32_t)steps));
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_servo4_ticked_equals_direct),
      cmocka_unit_test(test_msd_every_method),
      cmocka_unit_test(test_overruns_counted),
      cmocka_unit_test(test_failed_step_stops),
      cmocka_unit_test(test_step_cost),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
