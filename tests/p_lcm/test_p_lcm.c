/* test_p_lcm.c - the hilkit LCM types (the .lcm files of ports/lcm/msg) through the C that
 * lcm-gen generates, with no network: every check is on buffers in memory.
 *
 * - every type round-trips through the generated encode and decode with identical bits
 *   (signed zero, subnormal, extremes and a NaN payload among the values);
 * - the first 8 bytes of every encoding are the generated __hilkit_<type>_get_hash, big-endian;
 * - the fixed-size types (outputs, command, status) encode into static buffers of the declared
 *   HK_LCM_*_SIZE, which are their generated encoded sizes;
 * - refusals (negative returns), so the port can count them: every truncation of every type
 *   and every single-bit change of the fingerprint by the generated decode; a count n outside
 *   0..32 by hk_lcm_decode_command / _outputs (the generated decode takes the fixed layout as
 *   it is: asserted, so a change in lcm-gen is noticed); a string length beyond the buffer by
 *   the generated decode, and one beyond MAX_NAME, zero, negative or without its NUL by
 *   hk_lcm_decode_param_request; a message of one type read as another.
 * Builds: double, float, fixed (the types do not depend on the scalar). */
#include <stdio.h>
#include <string.h>

#include "hk_test.h"
#include "hk_lcm_msg.h"
#include "lcm_fill.h"

#define NSIG HILKIT_CHANNEL_DESC_T_MAX_SIGNALS

static uint8_t obuf[HK_LCM_OUTPUTS_SIZE];
static uint8_t cbuf[HK_LCM_COMMAND_SIZE];
static uint8_t sbuf[HK_LCM_STATUS_SIZE];
static uint8_t pbuf[HK_LCM_PARAM_REQUEST_MAX];
static uint8_t work[4096];
static uint8_t dbuf[4096];

static uint64_t be64(const uint8_t *b) {
  uint64_t v = 0;
  for (int i = 0; i < 8; i++)
    v = (v << 8) | b[i];
  return v;
}

/* Every strict prefix of buf[0 .. len-1] and every 1-bit change of its fingerprint refused. */
#define CHECK_REFUSALS(type, buf, len)                                                         \
  do {                                                                                         \
    for (int k = 0; k < (len); k++) {                                                          \
      type m_;                                                                                 \
      memset(&m_, 0, sizeof m_);                                                               \
      assert_true(type##_decode((buf), 0, k, &m_) < 0);                                        \
      type##_decode_cleanup(&m_); /* frees what a string decode took before it failed */     \
    }                                                                                          \
    for (int bit = 0; bit < 64; bit++) {                                                       \
      type m_;                                                                                 \
      memset(&m_, 0, sizeof m_);                                                               \
      memcpy(work, (buf), (size_t)(len));                                                      \
      work[bit / 8] ^= (uint8_t)(1u << (bit % 8));                                             \
      assert_int_equal(type##_decode(work, 0, (len), &m_), -1);                                \
      type##_decode_cleanup(&m_);                                                              \
    }                                                                                          \
  } while (0)

static void test_outputs(void **state) {
  (void)state;
  static hilkit_outputs_t m, d;
  memset(&m, 0, sizeof m);
  memset(&d, 0, sizeof d);
  lcm_fill_outputs(&m);
  assert_int_equal(hilkit_outputs_t_encoded_size(&m), HK_LCM_OUTPUTS_SIZE);
  assert_int_equal(hilkit_outputs_t_encode(obuf, 0, (int)sizeof obuf, &m), HK_LCM_OUTPUTS_SIZE);
  assert_true(be64(obuf) == (uint64_t)__hilkit_outputs_t_get_hash());
  assert_int_equal(hk_lcm_decode_outputs(obuf, HK_LCM_OUTPUTS_SIZE, &d), HK_LCM_OUTPUTS_SIZE);
  assert_memory_equal(&m, &d, sizeof m); /* both zeroed first: padding equal too */
  /* the buffer is exactly the size: one byte less refused by encode */
  assert_true(hilkit_outputs_t_encode(obuf, 0, HK_LCM_OUTPUTS_SIZE - 1, &m) < 0);
  CHECK_REFUSALS(hilkit_outputs_t, obuf, HK_LCM_OUTPUTS_SIZE);
  for (int k = 0; k < HK_LCM_OUTPUTS_SIZE; k++)
    assert_int_equal(hk_lcm_decode_outputs(obuf, k, &d), HK_LCM_E_DECODE);
}

static void test_command(void **state) {
  (void)state;
  static hilkit_command_t m, d;
  memset(&m, 0, sizeof m);
  memset(&d, 0, sizeof d);
  lcm_fill_command(&m);
  assert_int_equal(hilkit_command_t_encoded_size(&m), HK_LCM_COMMAND_SIZE);
  assert_int_equal(hilkit_command_t_encode(cbuf, 0, (int)sizeof cbuf, &m), HK_LCM_COMMAND_SIZE);
  assert_true(be64(cbuf) == (uint64_t)__hilkit_command_t_get_hash());
  assert_int_equal(hk_lcm_decode_command(cbuf, HK_LCM_COMMAND_SIZE, &d), HK_LCM_COMMAND_SIZE);
  assert_memory_equal(&m, &d, sizeof m);
  CHECK_REFUSALS(hilkit_command_t, cbuf, HK_LCM_COMMAND_SIZE);
  for (int k = 0; k < HK_LCM_COMMAND_SIZE; k++)
    assert_int_equal(hk_lcm_decode_command(cbuf, k, &d), HK_LCM_E_DECODE);
}

/* n is the byte after the fingerprint and the step (and t, for outputs) */
static void test_counts(void **state) {
  (void)state;
  static hilkit_command_t c;
  static hilkit_outputs_t o;
  static const int8_t bad[] = {33, 127, -1, -128};
  static const int8_t good[] = {0, 1, 32};
  for (size_t i = 0; i < sizeof bad; i++) {
    memcpy(work, cbuf, sizeof cbuf);
    work[16] = (uint8_t)bad[i];
    /* the fixed layout: the generated decode takes any n, the wrapper refuses */
    assert_int_equal(hilkit_command_t_decode(work, 0, HK_LCM_COMMAND_SIZE, &c),
                     HK_LCM_COMMAND_SIZE);
    assert_int_equal(c.n, bad[i]);
    assert_int_equal(hk_lcm_decode_command(work, HK_LCM_COMMAND_SIZE, &c), HK_LCM_E_COUNT);
    memcpy(work, obuf, sizeof obuf);
    work[24] = (uint8_t)bad[i];
    assert_int_equal(hilkit_outputs_t_decode(work, 0, HK_LCM_OUTPUTS_SIZE, &o),
                     HK_LCM_OUTPUTS_SIZE);
    assert_int_equal(hk_lcm_decode_outputs(work, HK_LCM_OUTPUTS_SIZE, &o), HK_LCM_E_COUNT);
  }
  for (size_t i = 0; i < sizeof good; i++) {
    memcpy(work, cbuf, sizeof cbuf);
    work[16] = (uint8_t)good[i];
    assert_int_equal(hk_lcm_decode_command(work, HK_LCM_COMMAND_SIZE, &c), HK_LCM_COMMAND_SIZE);
    assert_int_equal(c.n, good[i]);
  }
  /* a trailing byte: the generated decode ignores it, the wrapper refuses */
  memcpy(work, cbuf, sizeof cbuf);
  work[HK_LCM_COMMAND_SIZE] = 0;
  assert_int_equal(hilkit_command_t_decode(work, 0, HK_LCM_COMMAND_SIZE + 1, &c),
                   HK_LCM_COMMAND_SIZE);
  assert_int_equal(hk_lcm_decode_command(work, HK_LCM_COMMAND_SIZE + 1, &c), HK_LCM_E_LENGTH);
  /* one type read as another: the fingerprint differs */
  memcpy(work, obuf, sizeof obuf);
  assert_int_equal(hilkit_command_t_decode(work, 0, HK_LCM_OUTPUTS_SIZE, &c), -1);
  assert_int_equal(hilkit_outputs_t_decode(cbuf, 0, HK_LCM_COMMAND_SIZE, &o), -1);
}

static void test_status(void **state) {
  (void)state;
  static hilkit_status_t m, d;
  memset(&m, 0, sizeof m);
  memset(&d, 0, sizeof d);
  lcm_fill_status(&m);
  assert_int_equal(hilkit_status_t_encoded_size(&m), HK_LCM_STATUS_SIZE);
  assert_int_equal(hilkit_status_t_encode(sbuf, 0, (int)sizeof sbuf, &m), HK_LCM_STATUS_SIZE);
  assert_true(be64(sbuf) == (uint64_t)__hilkit_status_t_get_hash());
  assert_int_equal(hilkit_status_t_decode(sbuf, 0, HK_LCM_STATUS_SIZE, &d), HK_LCM_STATUS_SIZE);
  assert_memory_equal(&m, &d, sizeof m);
  CHECK_REFUSALS(hilkit_status_t, sbuf, HK_LCM_STATUS_SIZE);
}

static void test_param_request(void **state) {
  (void)state;
  static char name[HILKIT_PARAM_REQUEST_T_MAX_NAME];
  hilkit_param_request_t m, d;
  memset(&d, 0, sizeof d);
  /* the longest name accepted: MAX_NAME - 1 characters and the NUL */
  memset(name, 'a', sizeof name - 1);
  memcpy(name, "motor.R_a", 9);
  lcm_fill_param_request(&m, name);
  int len = hilkit_param_request_t_encoded_size(&m);
  assert_int_equal(len, HK_LCM_PARAM_REQUEST_MAX);
  assert_int_equal(hilkit_param_request_t_encode(pbuf, 0, (int)sizeof pbuf, &m), len);
  assert_true(be64(pbuf) == (uint64_t)__hilkit_param_request_t_get_hash());
  assert_int_equal(hk_lcm_decode_param_request(pbuf, len, &d), len);
  assert_true(d.request_id == m.request_id);
  assert_string_equal(d.name, name);
  assert_memory_equal(&d.value, &m.value, sizeof m.value);
  hilkit_param_request_t_decode_cleanup(&d);
  CHECK_REFUSALS(hilkit_param_request_t, pbuf, len);
  for (int k = 0; k < len; k++)
    assert_true(hk_lcm_decode_param_request(pbuf, k, &d) < 0); /* nothing held on refusal */

  /* a short name; then its string length made oversized, zero, negative, or the NUL lost */
  lcm_fill_param_request(&m, (char *)"motor.R_a");
  len = hilkit_param_request_t_encode(pbuf, 0, (int)sizeof pbuf, &m);
  assert_int_equal(len, 8 + 8 + 4 + 10 + 8);
  assert_int_equal(hk_lcm_decode_param_request(pbuf, len, &d), len);
  assert_string_equal(d.name, "motor.R_a");
  hilkit_param_request_t_decode_cleanup(&d);
  static const struct { uint32_t n; int gen_ok; int want; } cases[] = {
      {1000u, 1, HK_LCM_E_STRING},       /* beyond the buffer and MAX_NAME */
      {40u, 1, HK_LCM_E_DECODE},         /* within MAX_NAME, beyond the buffer */
      {0u, 0, HK_LCM_E_STRING},          /* generated decode: malloc(0), taken as "" */
      {0xffffffffu, 0, HK_LCM_E_STRING}, /* negative: malloc(SIZE_MAX) in the generated code */
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    memcpy(work, pbuf, (size_t)len);
    for (int b = 0; b < 4; b++)
      work[16 + b] = (uint8_t)(cases[i].n >> (24 - 8 * b));
    if (cases[i].gen_ok) { /* the generated decode refuses a length beyond the buffer */
      memset(&d, 0, sizeof d);
      assert_true(hilkit_param_request_t_decode(work, 0, len, &d) < 0);
      hilkit_param_request_t_decode_cleanup(&d); /* it had malloc'ed the claimed length */
    }
    assert_int_equal(hk_lcm_decode_param_request(work, len, &d), cases[i].want);
  }
  memcpy(work, pbuf, (size_t)len);
  work[20 + 9] = 'x'; /* the NUL */
  assert_int_equal(hk_lcm_decode_param_request(work, len, &d), HK_LCM_E_STRING);
  work[20 + 9] = 0;
  work[len] = 0;
  assert_int_equal(hk_lcm_decode_param_request(work, len + 1, &d), HK_LCM_E_LENGTH);
}

static void test_param_ack(void **state) {
  (void)state;
  hilkit_param_ack_t m, d;
  memset(&d, 0, sizeof d);
  lcm_fill_param_ack(&m, (char *)"motor.R_a = -1 below its minimum 0");
  int len = hilkit_param_ack_t_encoded_size(&m);
  assert_int_equal(len, 8 + 8 + 4 + 8 + 4 + (int)strlen(m.message) + 1);
  assert_int_equal(hilkit_param_ack_t_encode(work, 0, (int)sizeof work, &m), len);
  assert_true(be64(work) == (uint64_t)__hilkit_param_ack_t_get_hash());
  assert_int_equal(hilkit_param_ack_t_decode(work, 0, len, &d), len);
  assert_true(d.request_id == m.request_id && d.status == m.status);
  assert_true(d.applied_step == m.applied_step);
  assert_string_equal(d.message, m.message);
  hilkit_param_ack_t_decode_cleanup(&d);
  memcpy(dbuf, work, (size_t)len);
  CHECK_REFUSALS(hilkit_param_ack_t, dbuf, len);
}

static void test_channel_desc(void **state) {
  (void)state;
  static char names[NSIG][16], units[NSIG][8];
  static char *np[NSIG], *up[NSIG];
  for (int i = 0; i < NSIG; i++) {
    snprintf(names[i], sizeof names[i], "sig%d.y", i);
    snprintf(units[i], sizeof units[i], i % 2 ? "rad/s" : "N m");
    np[i] = names[i];
    up[i] = units[i];
  }
  static hilkit_channel_desc_t m, d;
  memset(&d, 0, sizeof d);
  lcm_fill_channel_desc(&m, (char *)"servo", np, up);
  int len = hilkit_channel_desc_t_encoded_size(&m);
  assert_true(len > 0 && len <= (int)sizeof dbuf);
  assert_int_equal(hilkit_channel_desc_t_encode(dbuf, 0, (int)sizeof dbuf, &m), len);
  assert_true(be64(dbuf) == (uint64_t)__hilkit_channel_desc_t_get_hash());
  assert_int_equal(hilkit_channel_desc_t_decode(dbuf, 0, len, &d), len);
  assert_string_equal(d.plant, "servo");
  assert_memory_equal(&d.h, &m.h, sizeof m.h);
  assert_memory_equal(&d.period, &m.period, sizeof m.period);
  assert_memory_equal(&d.in_timeout, &m.in_timeout, sizeof m.in_timeout);
  assert_int_equal(d.n_out, NSIG);
  assert_int_equal(d.n_in, NSIG);
  assert_memory_equal(d.in_safe, m.in_safe, sizeof m.in_safe);
  for (int i = 0; i < NSIG; i++) {
    assert_string_equal(d.out_name[i], m.out_name[i]);
    assert_string_equal(d.out_unit[i], m.out_unit[i]);
    assert_string_equal(d.in_name[i], m.in_name[i]);
    assert_string_equal(d.in_unit[i], m.in_unit[i]);
  }
  hilkit_channel_desc_t_decode_cleanup(&d);
  CHECK_REFUSALS(hilkit_channel_desc_t, dbuf, len);
}

/* the fingerprints are distinct (a message of one type is never taken for another) */
static void test_hashes_distinct(void **state) {
  (void)state;
  const int64_t h[] = {__hilkit_outputs_t_get_hash(), __hilkit_command_t_get_hash(),
                       __hilkit_status_t_get_hash(), __hilkit_param_request_t_get_hash(),
                       __hilkit_param_ack_t_get_hash(), __hilkit_channel_desc_t_get_hash()};
  for (size_t i = 0; i < sizeof h / sizeof h[0]; i++)
    for (size_t j = i + 1; j < sizeof h / sizeof h[0]; j++)
      assert_true(h[i] != h[j]);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_outputs),      cmocka_unit_test(test_command),
      cmocka_unit_test(test_counts),       cmocka_unit_test(test_status),
      cmocka_unit_test(test_param_request), cmocka_unit_test(test_param_ack),
      cmocka_unit_test(test_channel_desc), cmocka_unit_test(test_hashes_distinct),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
