/* hk_rot.c - rotations (the book's ch. 6.2-6.9). */
#include "hk_rot.h"

#include "hk_math.h"

/* below this |phi| the rotation vector's sin(|phi|/2)/|phi| is the series 1/2 - |phi|^2/48, whose
 * next term |phi|^4/3840 is below the build's resolution there (fixed: the direct quotient of two
 * values a few LSB large would be noise) */
#if HK_SCALAR == HK_SCALAR_DOUBLE
#define ROT_SMALL HK_R(1e-4)
#elif HK_SCALAR == HK_SCALAR_FLOAT
#define ROT_SMALL HK_R(1e-2)
#else
#define ROT_SMALL HK_R(0.25)
#endif

static hk_real twice(hk_real a) { return hk_add(a, a); }
static hk_real half(hk_real a) { return hk_mul(a, HK_R(0.5)); }

/* largest |a_i| of n values (n <= 4) */
static hk_real max_abs(const hk_real *a, int n) {
  hk_real m = hk_abs(a[0]);
  for (int i = 1; i < n && i < 4; i++) m = hk_max(m, hk_abs(a[i]));
  return m;
}

/* sum of squares of n values (n <= 4) with one rounding per term */
static hk_real sumsq(const hk_real *a, int n) {
  hk_real s = hk_mul(a[0], a[0]);
  for (int i = 1; i < n && i < 4; i++) s = hk_madd(s, a[i], a[i]);
  return s;
}

/* a vector's scale is kept where squares neither overflow nor fall below resolution: a unit
 * quaternion's largest component is >= 1/2, so the common case divides nothing */
static int needs_scaling(hk_real m) { return hk_lt(m, HK_R(0.5)) || hk_gt(m, HK_R(100)); }

/* |a| of n values (n <= 4) */
static hk_real norm_n(const hk_real *a, int n) {
  hk_real m = max_abs(a, n);
  if (hk_eq(m, HK_R(0))) return HK_R(0);
  if (!needs_scaling(m)) return hk_sqrt(sumsq(a, n));
  hk_real b[4] = {HK_RINIT(0), HK_RINIT(0), HK_RINIT(0), HK_RINIT(0)};
  for (int i = 0; i < n && i < 4; i++) b[i] = hk_div(a[i], m);
  return hk_mul(m, hk_sqrt(sumsq(b, n)));
}

/* out = a/|a| for n values (n <= 4); returns 0 (out untouched) when a = 0 */
static int unit_n(const hk_real *a, int n, hk_real *out) {
  hk_real m = max_abs(a, n);
  if (hk_eq(m, HK_R(0))) return 0;
  hk_real b[4] = {HK_RINIT(0), HK_RINIT(0), HK_RINIT(0), HK_RINIT(0)};
  int sc = needs_scaling(m);
  for (int i = 0; i < n && i < 4; i++) b[i] = sc ? hk_div(a[i], m) : a[i];
  hk_real r = hk_sqrt(sumsq(b, n));
  for (int i = 0; i < n && i < 4; i++) out[i] = hk_div(b[i], r);
  return 1;
}

/* ---- 3-vectors and 3x3 matrices ---- */

void hk_vec3_cross(const hk_real a[3], const hk_real b[3], hk_real out[3]) {
  hk_real x = hk_msub(hk_mul(a[1], b[2]), a[2], b[1]);
  hk_real y = hk_msub(hk_mul(a[2], b[0]), a[0], b[2]);
  hk_real z = hk_msub(hk_mul(a[0], b[1]), a[1], b[0]);
  out[0] = x, out[1] = y, out[2] = z;
}

hk_real hk_vec3_dot(const hk_real a[3], const hk_real b[3]) {
  return hk_madd(hk_madd(hk_mul(a[0], b[0]), a[1], b[1]), a[2], b[2]);
}

hk_real hk_vec3_norm(const hk_real a[3]) { return norm_n(a, 3); }

void hk_skew(const hk_real a[3], hk_real S[9]) {
  S[0] = HK_R(0), S[1] = hk_neg(a[2]), S[2] = a[1];
  S[3] = a[2], S[4] = HK_R(0), S[5] = hk_neg(a[0]);
  S[6] = hk_neg(a[1]), S[7] = a[0], S[8] = HK_R(0);
}

void hk_mat3_mul(const hk_real A[9], const hk_real B[9], hk_real C[9]) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      C[3 * i + j] = hk_madd(hk_madd(hk_mul(A[3 * i], B[j]), A[3 * i + 1], B[3 + j]), A[3 * i + 2], B[6 + j]);
}

void hk_mat3_tmul(const hk_real A[9], const hk_real B[9], hk_real C[9]) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      C[3 * i + j] = hk_madd(hk_madd(hk_mul(A[i], B[j]), A[3 + i], B[3 + j]), A[6 + i], B[6 + j]);
}

void hk_mat3_vec(const hk_real A[9], const hk_real v[3], hk_real out[3]) {
  for (int i = 0; i < 3; i++) out[i] = hk_madd(hk_madd(hk_mul(A[3 * i], v[0]), A[3 * i + 1], v[1]), A[3 * i + 2], v[2]);
}

void hk_mat3_tvec(const hk_real A[9], const hk_real v[3], hk_real out[3]) {
  for (int i = 0; i < 3; i++) out[i] = hk_madd(hk_madd(hk_mul(A[i], v[0]), A[3 + i], v[1]), A[6 + i], v[2]);
}

void hk_mat3_transpose(const hk_real A[9], hk_real At[9]) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) At[3 * j + i] = A[3 * i + j];
}

/* ---- simple rotations and Euler angles ---- */

static void set_rows(hk_real R[9], hk_real a, hk_real b, hk_real c, hk_real d, hk_real e, hk_real f, hk_real g,
                     hk_real h, hk_real i) {
  R[0] = a, R[1] = b, R[2] = c, R[3] = d, R[4] = e, R[5] = f, R[6] = g, R[7] = h, R[8] = i;
}

void hk_rot_x(hk_real angle, hk_real R[9]) {
  hk_real c = hk_cos(angle), s = hk_sin(angle);
  set_rows(R, HK_R(1), HK_R(0), HK_R(0), HK_R(0), c, hk_neg(s), HK_R(0), s, c);
}

void hk_rot_y(hk_real angle, hk_real R[9]) {
  hk_real c = hk_cos(angle), s = hk_sin(angle);
  set_rows(R, c, HK_R(0), s, HK_R(0), HK_R(1), HK_R(0), hk_neg(s), HK_R(0), c);
}

void hk_rot_z(hk_real angle, hk_real R[9]) {
  hk_real c = hk_cos(angle), s = hk_sin(angle);
  set_rows(R, c, hk_neg(s), HK_R(0), s, c, HK_R(0), HK_R(0), HK_R(0), HK_R(1));
}

void hk_rpy_to_rot(hk_real roll, hk_real pitch, hk_real yaw, hk_real R[9]) {
  hk_real cf = hk_cos(roll), sf = hk_sin(roll), ct = hk_cos(pitch), st = hk_sin(pitch);
  hk_real cp = hk_cos(yaw), sp = hk_sin(yaw);
  hk_real stcf = hk_mul(st, cf), stsf = hk_mul(st, sf);
  set_rows(R, hk_mul(cp, ct), hk_msub(hk_mul(cp, stsf), sp, cf), hk_madd(hk_mul(cp, stcf), sp, sf),
           hk_mul(sp, ct), hk_madd(hk_mul(sp, stsf), cp, cf), hk_msub(hk_mul(sp, stcf), cp, sf),
           hk_neg(st), hk_mul(ct, sf), hk_mul(ct, cf));
}

void hk_rot_to_rpy(const hk_real R[9], hk_real rpy[3]) {
  /* yaw from the first column; cos(pitch) = cy r11 + sy r21 and the roll from the elements that
   * do not vanish at the singularity (sin roll = sy r13 - cy r23, cos roll = cy r22 - sy r12),
   * so the angles reproduce R there too and no square falls below resolution */
  hk_real yaw = hk_atan2(R[3], R[0]);
  hk_real cy = hk_cos(yaw), sy = hk_sin(yaw);
  hk_real cp = hk_max(hk_madd(hk_mul(cy, R[0]), sy, R[3]), HK_R(0));
  rpy[1] = hk_atan2(hk_neg(R[6]), cp);
  rpy[0] = hk_atan2(hk_msub(hk_mul(sy, R[2]), cy, R[5]), hk_msub(hk_mul(cy, R[4]), sy, R[1]));
  rpy[2] = yaw;
}

void hk_zyz_to_rot(hk_real phi, hk_real theta, hk_real psi, hk_real R[9]) {
  hk_real cf = hk_cos(phi), sf = hk_sin(phi), ct = hk_cos(theta), st = hk_sin(theta);
  hk_real cp = hk_cos(psi), sp = hk_sin(psi);
  hk_real ctcf = hk_mul(ct, cf), ctsf = hk_mul(ct, sf);
  set_rows(R, hk_msub(hk_mul(cp, ctcf), sp, sf), hk_neg(hk_madd(hk_mul(cp, ctsf), sp, cf)), hk_mul(cp, st),
           hk_madd(hk_mul(sp, ctcf), cp, sf), hk_msub(hk_mul(cp, cf), sp, ctsf), hk_mul(sp, st),
           hk_neg(hk_mul(st, cf)), hk_mul(st, sf), ct);
}

void hk_rot_to_zyz(const hk_real R[9], hk_real zyz[3]) {
  /* psi from the third column; sin(theta) = cp r13 + sp r23 >= 0; phi from elements that do not
   * vanish at theta = 0 or pi (sin phi = cp r21 - sp r11, cos phi = cp r22 - sp r12) */
  hk_real psi = hk_atan2(R[5], R[2]);
  hk_real cp = hk_cos(psi), sp = hk_sin(psi);
  hk_real st = hk_max(hk_madd(hk_mul(cp, R[2]), sp, R[5]), HK_R(0));
  zyz[1] = hk_atan2(st, R[8]);
  zyz[0] = hk_atan2(hk_msub(hk_mul(cp, R[3]), sp, R[0]), hk_msub(hk_mul(cp, R[4]), sp, R[1]));
  zyz[2] = psi;
}

/* ---- angle-axis ---- */

void hk_angle_axis_to_quat(hk_real angle, const hk_real k[3], hk_real q[4]) {
  hk_real u[3];
  if (!unit_n(k, 3, u)) {
    q[0] = HK_R(1), q[1] = q[2] = q[3] = HK_R(0);
    return;
  }
  hk_real h = half(angle), s = hk_sin(h);
  q[0] = hk_cos(h);
  for (int i = 0; i < 3; i++) q[i + 1] = hk_mul(u[i], s);
}

void hk_angle_axis_to_rot(hk_real angle, const hk_real k[3], hk_real R[9]) {
  hk_real q[4];
  hk_angle_axis_to_quat(angle, k, q);
  hk_quat_to_rot(q, R);
}

hk_real hk_quat_to_angle_axis(const hk_real q[4], hk_real k[3]) {
  hk_real e[3] = {q[1], q[2], q[3]};
  if (hk_lt(q[0], HK_R(0))) e[0] = hk_neg(e[0]), e[1] = hk_neg(e[1]), e[2] = hk_neg(e[2]);
  if (!unit_n(e, 3, k)) {
    k[0] = HK_R(1), k[1] = k[2] = HK_R(0);
    return HK_R(0);
  }
  return twice(hk_atan2(norm_n(e, 3), hk_abs(q[0])));
}

/* ---- unit quaternions ---- */

void hk_quat_mul(const hk_real p[4], const hk_real q[4], hk_real r[4]) {
  /* (6.172): (p0 q0 - pe.qe, p0 qe + q0 pe + pe x qe) */
  hk_real r0 = hk_msub(hk_msub(hk_msub(hk_mul(p[0], q[0]), p[1], q[1]), p[2], q[2]), p[3], q[3]);
  hk_real r1 = hk_msub(hk_madd(hk_madd(hk_mul(p[0], q[1]), p[1], q[0]), p[2], q[3]), p[3], q[2]);
  hk_real r2 = hk_madd(hk_madd(hk_msub(hk_mul(p[0], q[2]), p[1], q[3]), p[2], q[0]), p[3], q[1]);
  hk_real r3 = hk_madd(hk_msub(hk_madd(hk_mul(p[0], q[3]), p[1], q[2]), p[2], q[1]), p[3], q[0]);
  r[0] = r0, r[1] = r1, r[2] = r2, r[3] = r3;
}

void hk_quat_conj(const hk_real q[4], hk_real r[4]) {
  r[0] = q[0], r[1] = hk_neg(q[1]), r[2] = hk_neg(q[2]), r[3] = hk_neg(q[3]);
}

void hk_quat_rotate(const hk_real q[4], const hk_real v[3], hk_real out[3]) {
  /* (6.166) applied to v: R v = v + eta t + eps x t with t = 2 eps x v (no 3x3 matrix) */
  const hk_real *e = q + 1;
  hk_real t[3], u[3];
  hk_vec3_cross(e, v, t);
  for (int i = 0; i < 3; i++) t[i] = twice(t[i]);
  hk_vec3_cross(e, t, u);
  for (int i = 0; i < 3; i++) out[i] = hk_add(hk_madd(v[i], q[0], t[i]), u[i]);
}

void hk_quat_rotate_inv(const hk_real q[4], const hk_real v[3], hk_real out[3]) {
  hk_real c[4];
  hk_quat_conj(q, c);
  hk_quat_rotate(c, v, out);
}

void hk_quat_to_rot(const hk_real q[4], hk_real R[9]) {
  hk_real n = q[0], a = q[1], b = q[2], c = q[3];
  hk_real aa = hk_mul(a, a), bb = hk_mul(b, b), cc = hk_mul(c, c);
  hk_real ab = hk_mul(a, b), ac = hk_mul(a, c), bc = hk_mul(b, c);
  /* (6.215) */
  set_rows(R, hk_sub(HK_R(1), twice(hk_add(bb, cc))), twice(hk_msub(ab, c, n)), twice(hk_madd(ac, b, n)),
           twice(hk_madd(ab, c, n)), hk_sub(HK_R(1), twice(hk_add(aa, cc))), twice(hk_msub(bc, a, n)),
           twice(hk_msub(ac, b, n)), twice(hk_madd(bc, a, n)), hk_sub(HK_R(1), twice(hk_add(aa, bb))));
}

void hk_rot_to_quat(const hk_real R[9], hk_real q[4]) {
  /* Shepperd (6.216)-(6.229): z = 2q; z_i^2 = 1 + 2 r_ii - T with r_00 = T; the largest of
   * (T, r11, r22, r33) gives |z_i| >= 1, so every quotient is <= 2 in magnitude */
  hk_real T = hk_add(hk_add(R[0], R[4]), R[8]);
  int i = 0;
  hk_real best = T;
  for (int j = 1; j < 4; j++)
    if (hk_gt(R[4 * (j - 1)], best)) best = R[4 * (j - 1)], i = j;
  hk_real rad = i == 0 ? hk_add(HK_R(1), T) : hk_sub(hk_add(HK_R(1), twice(best)), T);
  hk_real z = hk_sqrt(hk_max(rad, HK_R(0)));
  hk_real d = twice(z); /* q_j = (z_i z_j)/(2 z_i) */
  hk_real s32 = hk_sub(R[7], R[5]), s13 = hk_sub(R[2], R[6]), s21 = hk_sub(R[3], R[1]);
  hk_real a12 = hk_add(R[1], R[3]), a13 = hk_add(R[2], R[6]), a23 = hk_add(R[5], R[7]);
  hk_real zi = half(z);
  switch (i) {
  case 0:
    q[0] = zi, q[1] = hk_div(s32, d), q[2] = hk_div(s13, d), q[3] = hk_div(s21, d);
    break;
  case 1:
    q[0] = hk_div(s32, d), q[1] = zi, q[2] = hk_div(a12, d), q[3] = hk_div(a13, d);
    break;
  case 2:
    q[0] = hk_div(s13, d), q[1] = hk_div(a12, d), q[2] = zi, q[3] = hk_div(a23, d);
    break;
  default:
    q[0] = hk_div(s21, d), q[1] = hk_div(a13, d), q[2] = hk_div(a23, d), q[3] = zi;
    break;
  }
  hk_quat_canon(q);
  hk_quat_normalize(q);
}

void hk_quat_normalize(hk_real q[4]) {
  if (!unit_n(q, 4, q)) q[0] = HK_R(1), q[1] = q[2] = q[3] = HK_R(0);
}

hk_real hk_quat_norm(const hk_real q[4]) { return norm_n(q, 4); }

void hk_quat_canon(hk_real q[4]) {
  if (hk_lt(q[0], HK_R(0)))
    for (int i = 0; i < 4; i++) q[i] = hk_neg(q[i]);
}

/* ---- other parameterisations ---- */

void hk_quat_to_rotvec(const hk_real q[4], hk_real phi[3]) {
  hk_real e[3] = {q[1], q[2], q[3]};
  if (hk_lt(q[0], HK_R(0))) e[0] = hk_neg(e[0]), e[1] = hk_neg(e[1]), e[2] = hk_neg(e[2]);
  hk_real s = norm_n(e, 3);
  /* angle/|eps| = 2 atan2(s, |eta|)/s, in [2, pi] for a unit q; 2 where s is 0 (or underflows) */
  hk_real f = hk_eq(s, HK_R(0)) ? HK_R(2) : hk_div(twice(hk_atan2(s, hk_abs(q[0]))), s);
  for (int i = 0; i < 3; i++) phi[i] = hk_mul(f, e[i]);
}

void hk_rotvec_to_quat(const hk_real phi[3], hk_real q[4]) {
  hk_real th = norm_n(phi, 3), h = half(th);
  hk_real f = hk_lt(th, ROT_SMALL) ? hk_msub(HK_R(0.5), hk_mul(th, th), HK_R(1.0 / 48.0)) : hk_div(hk_sin(h), th);
  q[0] = hk_cos(h);
  for (int i = 0; i < 3; i++) q[i + 1] = hk_mul(f, phi[i]);
}

void hk_quat_to_euler_vec(const hk_real q[4], hk_real e[3]) {
  for (int i = 0; i < 3; i++) e[i] = twice(hk_mul(q[0], q[i + 1]));
}

void hk_rot_to_euler_vec(const hk_real R[9], hk_real e[3]) {
  e[0] = half(hk_sub(R[7], R[5]));
  e[1] = half(hk_sub(R[2], R[6]));
  e[2] = half(hk_sub(R[3], R[1]));
}

void hk_quat_to_rodrigues(const hk_real q[4], hk_real rho[3]) {
  for (int i = 0; i < 3; i++) rho[i] = hk_div(q[i + 1], q[0]);
}

void hk_rodrigues_to_quat(const hk_real rho[3], hk_real q[4]) {
  q[0] = HK_R(1), q[1] = rho[0], q[2] = rho[1], q[3] = rho[2];
  hk_quat_normalize(q);
}

void hk_cayley(const hk_real a[3], hk_real R[9]) {
  /* cay(a) = R of the Rodrigues vector a/2 (6.251): q proportional to (1, a/2), i.e. to (2, a) */
  hk_real q[4] = {HK_R(2), a[0], a[1], a[2]};
  hk_quat_normalize(q);
  hk_quat_to_rot(q, R);
}

/* ---- kinematics ---- */

/* 1/2 q (x) (0, w) (ref = 0) or 1/2 (0, w) (x) q (ref = 1): eta' = -eps.w/2 and
 * eps' = (eta w +- eps x w)/2 */
static void kin(const hk_real q[4], const hk_real w[3], int ref, hk_real dq[4]) {
  hk_real c[3];
  hk_vec3_cross(q + 1, w, c);
  dq[0] = half(hk_neg(hk_vec3_dot(q + 1, w)));
  for (int i = 0; i < 3; i++) dq[i + 1] = half(hk_madd(ref ? hk_neg(c[i]) : c[i], q[0], w[i]));
}

void hk_quat_kin(const hk_real q[4], const hk_real w[3], hk_real dq[4]) {
  kin(q, w, 0, dq); /* (6.329)-(6.330) */
}

void hk_quat_kin_ref(const hk_real q[4], const hk_real w_a[3], hk_real dq[4]) {
  kin(q, w_a, 1, dq); /* (6.331)-(6.332) */
}

void hk_quat_cayley_step(hk_real q[4], const hk_real w[3], hk_real h) {
  /* implicit midpoint of q' = A q, A skew: q+ = (I - hA/2)^-1 (I + hA/2) q. A is the right
   * product with (0, w/2), so q+ = q (x) (1, c) (x) (1, c)/(1 + |c|^2) with c = h w/4, i.e.
   * q+ = a q + s (q (x) (0, w)), a = (1 - |c|^2)/(1 + |c|^2), s = (h/2)/(1 + |c|^2). */
  hk_real c[3], dq[4];
  hk_real h4 = hk_mul(h, HK_R(0.25));
  for (int i = 0; i < 3; i++) c[i] = hk_mul(h4, w[i]);
  hk_real cc = sumsq(c, 3), d = hk_add(HK_R(1), cc);
  hk_real a = hk_div(hk_sub(HK_R(1), cc), d), s = hk_div(h, d); /* s (q (x) (0,w)) = (h/d) q' */
  hk_quat_kin(q, w, dq);
  for (int i = 0; i < 4; i++) q[i] = hk_madd(hk_mul(a, q[i]), s, dq[i]);
#if HK_SCALAR != HK_SCALAR_DOUBLE
  /* the Newton factor (3 - q^T q)/2 for 1/|q|: one rounding per component and
   * radial, where a full normalisation rounds twice */
  hk_real k = hk_mul(hk_sub(HK_R(3), sumsq(q, 4)), HK_R(0.5));
  for (int i = 0; i < 4; i++) q[i] = hk_mul(k, q[i]);
#endif
}

void hk_quat_cayley_step_c(hk_real q[4], const hk_real w[3], hk_coef h) {
#if HK_SCALAR == HK_SCALAR_FIXED
  /* q + h q' with one rounding (h in Q.32), then back onto |q| = 1: the direction is the Cayley
   * step's, (1 - |c|^2) q + (h/2) q (x) (0, w), to O(|c|^2 h|w|) */
  hk_real dq[4];
  hk_quat_kin(q, w, dq);
  for (int i = 0; i < 4; i++) q[i] = hk_coef_madd(q[i], h, dq[i]);
  hk_quat_normalize(q);
#else
  hk_quat_cayley_step(q, w, h);
#endif
}

void hk_cayley_coef_init(hk_cayley_coef *c, double h) {
  c->h = hk_from_double(h);
  c->hc = hk_coef_of(h);
  c->hh16 = hk_coef_of(-16.0 * h * h);
}

void hk_quat_cayley_step_acc(hk_acc q[4], const hk_real w[3], const hk_cayley_coef *c) {
#if HK_SCALAR == HK_SCALAR_FIXED
  /* q+ is proportional to (1 - |c|^2) q + (h/2) q (x) (0, w) = q - 16 h^2 |w/16|^2 q + h q',
   * c = h w/4 (hk_quat_cayley_step); w/16 keeps |w/16|^2 in range for |w| <= 1e3 */
  hk_real x[4], dq[4], ws[3];
  for (int i = 0; i < 4; i++) x[i] = hk_acc_real(q[i]);
  for (int i = 0; i < 3; i++) ws[i] = hk_mul(w[i], HK_R(1.0 / 16.0));
  hk_real ww = sumsq(ws, 3);
  hk_quat_kin(x, w, dq);
  for (int i = 0; i < 4; i++) q[i] = hk_acc_madd(hk_acc_madd(q[i], c->hc, dq[i]), c->hh16, hk_mul(ww, x[i]));
  /* radial Newton step for 1/|q| in Q31.32: the direction keeps the accumulator's bits */
  for (int i = 0; i < 4; i++) x[i] = hk_acc_real(q[i]);
  hk_real k = hk_mul(hk_sub(HK_R(3), sumsq(x, 4)), HK_R(0.5));
  for (int i = 0; i < 4; i++) q[i] = (hk_acc){hk__acc_sat(hk__rsh(q[i].v * k.v, HK_FIX_FRAC))};
#elif HK_SCALAR == HK_SCALAR_FLOAT
  /* the Cayley map renormalises the quaternion each step: nothing small to accumulate */
  hk_real x[4];
  for (int i = 0; i < 4; i++) x[i] = hk_acc_real(q[i]);
  hk_quat_cayley_step(x, w, c->h);
  for (int i = 0; i < 4; i++) q[i] = hk_acc_of(x[i]);
#else
  hk_quat_cayley_step(q, w, c->h);
#endif
}
