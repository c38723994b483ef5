/* hk_rot.h - rotations: 3-vectors, 3x3 matrices, Euler angles, angle-axis, unit quaternions,
 * and the quaternion kinematics, in every scalar build.
 *
 * Book ch. 6.2-6.9. Conventions, fixed here
 * for every caller:
 * - arrays: a vector is hk_real[3]; a 3x3 matrix is hk_real[9], row-major (R[3*i + j] = r_(i+1)(j+1));
 * - a quaternion is hk_real[4] = (eta, eps1, eps2, eps3): scalar part first, eta = cos(theta/2),
 *   eps = k sin(theta/2) (6.158); the product is Hamilton's (6.172): ij = k;
 * - R = R(q) = R_b^a maps body-frame coordinates to reference-frame coordinates, v_ref = R v_body
 *   (6.91), and equals (6.166): R = I + 2 eta S(eps) + 2 S(eps) S(eps); R(p (x) q) = R(p) R(q) (6.205);
 * - angles in radians; roll-pitch-yaw R = Rz(yaw) Ry(pitch) Rx(roll) (6.125), vector
 *   (roll, pitch, yaw) = (phi, theta, psi); classical Euler angles R = Rz(psi) Ry(theta) Rz(phi)
 *   ((6.126) corrected), vector (phi, theta, psi) in the same roles;
 * - body rate w = omega_ab^b: q' = 1/2 q (x) (0, w) (6.326 corrected).
 * Eigen agrees on the product, R(q) and q*v, but stores (x, y, z, w); its
 * matrix-to-quaternion may return -q (compare up to sign); eulerAngles(2,1,0) is (yaw, pitch, roll).
 *
 * Fixed point (Q15.16): every quaternion and matrix entry stays in [-1, 1] and every
 * intermediate below 4 in magnitude by construction: Shepperd's branch takes the largest
 * diagonal term, so its divisor is >= 1; norms and normalisation
 * divide by the largest component first, so nothing squares out of range or below resolution;
 * Euler-angle extraction uses atan2 only (no asin/acos), with the cos(pitch) that the gimbal
 * singularity drives to 0 formed without squares. Accuracy is a few LSB (1.5e-5) per call.
 * Never allocates, no recursion, no data-dependent loops.
 */
#ifndef HK_ROT_H
#define HK_ROT_H

#include "hk_real.h"

/* ---- 3-vectors and 3x3 matrices (6.14) ---- */

/** out = a x b (out may alias a or b). */
void hk_vec3_cross(const hk_real a[3], const hk_real b[3], hk_real out[3]);
/** a . b */
hk_real hk_vec3_dot(const hk_real a[3], const hk_real b[3]);
/** |a|, scaled by its largest component so it neither overflows nor underflows in fixed point. */
hk_real hk_vec3_norm(const hk_real a[3]);
/** Skew matrix S(a) (6.14): S(a) b = a x b. */
void hk_skew(const hk_real a[3], hk_real S[9]);
/** C = A B (C may not alias A or B). */
void hk_mat3_mul(const hk_real A[9], const hk_real B[9], hk_real C[9]);
/** C = A^T B (C may not alias A or B); e.g. the deviation R_d^T R of (6.300). */
void hk_mat3_tmul(const hk_real A[9], const hk_real B[9], hk_real C[9]);
/** out = A v (out may not alias v). */
void hk_mat3_vec(const hk_real A[9], const hk_real v[3], hk_real out[3]);
/** out = A^T v (out may not alias v): reference to body coordinates for a rotation A. */
void hk_mat3_tvec(const hk_real A[9], const hk_real v[3], hk_real out[3]);
/** At = A^T (At may not alias A). */
void hk_mat3_transpose(const hk_real A[9], hk_real At[9]);

/* ---- simple rotations and Euler angles (6.4.4, 6.5) ---- */

/** Rx(angle) (6.101). */
void hk_rot_x(hk_real angle, hk_real R[9]);
/** Ry(angle) (6.102). */
void hk_rot_y(hk_real angle, hk_real R[9]);
/** Rz(angle) (6.103). */
void hk_rot_z(hk_real angle, hk_real R[9]);
/** Roll-pitch-yaw (6.125): R = Rz(yaw) Ry(pitch) Rx(roll). */
void hk_rpy_to_rot(hk_real roll, hk_real pitch, hk_real yaw, hk_real R[9]);
/** rpy = (roll, pitch, yaw) of R, roll and yaw in (-pi, pi], pitch in [-pi/2, pi/2]. At the
 *  singularity (cos pitch = 0) only roll - yaw (pitch = pi/2) or roll + yaw
 *  (pitch = -pi/2) is defined; the result still reproduces R, with yaw from atan2(r21, r11). */
void hk_rot_to_rpy(const hk_real R[9], hk_real rpy[3]);
/** Classical (ZYZ) Euler angles, (6.126) corrected: R = Rz(psi) Ry(theta) Rz(phi). */
void hk_zyz_to_rot(hk_real phi, hk_real theta, hk_real psi, hk_real R[9]);
/** zyz = (phi, theta, psi) of R with theta in [0, pi], phi and psi in (-pi, pi]; at theta = 0
 *  or pi only phi + psi or phi - psi is defined; the result still reproduces R. */
void hk_rot_to_zyz(const hk_real R[9], hk_real zyz[3]);

/* ---- angle-axis (6.6) ---- */

/** R_{k,angle} (6.140) = exp(angle S(k)) (6.152); k is normalised here (k = 0 gives I). */
void hk_angle_axis_to_rot(hk_real angle, const hk_real k[3], hk_real R[9]);
/** Quaternion (cos(angle/2), k sin(angle/2)) (6.158); k is normalised here (k = 0: identity). */
void hk_angle_axis_to_quat(hk_real angle, const hk_real k[3], hk_real q[4]);
/** angle in [0, pi] and unit axis k of q: angle = 2 atan2(|eps|, |eta|);
 *  k = (1, 0, 0) at angle 0, where it is undefined. Returns the angle. */
hk_real hk_quat_to_angle_axis(const hk_real q[4], hk_real k[3]);

/* ---- unit quaternions (Euler parameters, 6.7) ---- */

/** r = p (x) q, the Hamilton product (6.172); r may alias p or q. */
void hk_quat_mul(const hk_real p[4], const hk_real q[4], hk_real r[4]);
/** r = conj(q) = (eta, -eps) (6.188), the inverse of a unit quaternion; r may alias q. */
void hk_quat_conj(const hk_real q[4], hk_real r[4]);
/** out = R(q) v, i.e. (0, out) = q (x) (0, v) (x) conj(q) (6.198); out may not alias v. */
void hk_quat_rotate(const hk_real q[4], const hk_real v[3], hk_real out[3]);
/** out = R(q)^T v = R(conj q) v: reference to body coordinates; out may not alias v. */
void hk_quat_rotate_inv(const hk_real q[4], const hk_real v[3], hk_real out[3]);
/** R = R(q) (6.166), element form (6.215); q is taken as unit (not normalised here). */
void hk_quat_to_rot(const hk_real q[4], hk_real R[9]);
/** q of a rotation matrix by Shepperd's method (6.216)-(6.229) with the symmetric relations the
 *  book omits: the largest of (trace, r11, r22, r33) picks the branch, the
 *  radicand is clamped at 0, eta >= 0, and the result is normalised. */
void hk_rot_to_quat(const hk_real R[9], hk_real q[4]);
/** q := q/|q| (6.338), scaled by the largest component first (no overflow, no underflow); a zero
 *  quaternion becomes the identity. */
void hk_quat_normalize(hk_real q[4]);
/** |q|, scaled by its largest component (no overflow in fixed point). */
hk_real hk_quat_norm(const hk_real q[4]);
/** q := -q when eta < 0 (the same rotation, 6.167): for interfaces and comparisons only, never
 *  on an integrated state. */
void hk_quat_canon(hk_real q[4]);

/* ---- other parameterisations (6.7.7-6.7.8) ---- */

/** Rotation vector phi = angle k (the exponential coordinates, |phi| <= pi; not the book's
 *  "Euler rotation vector" e = k sin(angle), for which see hk_quat_to_euler_vec): the log map
 *  of q, with q canonicalised to eta >= 0 first. */
void hk_quat_to_rotvec(const hk_real q[4], hk_real phi[3]);
/** q = exp of the rotation vector: (cos(|phi|/2), phi sin(|phi|/2)/|phi|), any |phi| in range. */
void hk_rotvec_to_quat(const hk_real phi[3], hk_real q[4]);
/** The book's Euler rotation vector e = k sin(angle) = 2 eta eps (6.230), (6.339): an attitude
 *  error measure, ambiguous beyond pi/2. */
void hk_quat_to_euler_vec(const hk_real q[4], hk_real e[3]);
/** e = (r32 - r23, r13 - r31, r21 - r12)/2 (6.234). */
void hk_rot_to_euler_vec(const hk_real R[9], hk_real e[3]);
/** Euler-Rodrigues parameters (Gibbs vector) rho = eps/eta = k tan(angle/2) (6.242); undefined at
 *  angle = pi (eta = 0: the fixed build saturates and counts a division by zero). */
void hk_quat_to_rodrigues(const hk_real q[4], hk_real rho[3]);
/** q = (1, rho)/sqrt(1 + rho^T rho) (6.244), any rho in range. */
void hk_rodrigues_to_quat(const hk_real rho[3], hk_real q[4]);
/** The book's Cayley transform (6.250): R = cay(a) = (I + S(a)/2)(I - S(a)/2)^-1, the rotation
 *  about a/|a| by 2 atan(|a|/2) (so cay(2 rho) is (6.245), (6.251)). */
void hk_cayley(const hk_real a[3], hk_real R[9]);

/* ---- kinematics (6.9.5-6.9.6, 14.9) ---- */

/** dq = q' = 1/2 q (x) (0, w) for the body rate w (6.326), (6.329)-(6.330). */
void hk_quat_kin(const hk_real q[4], const hk_real w[3], hk_real dq[4]);
/** dq = q' = 1/2 (0, w_a) (x) q for the rate w_a in reference coordinates (6.326), (6.331)-(6.332). */
void hk_quat_kin_ref(const hk_real q[4], const hk_real w_a[3], hk_real dq[4]);
/** One implicit-midpoint step of q' = 1/2 q (x) (0, w) with w held over the step h (14.134): the
 *  Cayley map q := q (x) ((1 - |c|^2), 2c)/(1 + |c|^2), c = h w/4, orthogonal, so
 *  |q| is kept in exact arithmetic without projection or iteration. Double: nothing else (|q|
 *  drifts only by round-off). Float and fixed: followed by the radial Newton factor
 *  (3 - q^T q)/2 for 1/|q|, since their round-off per step (6e-8, 1.5e-5) would
 *  otherwise walk |q| away from 1. Fixed: h is an hk_real (quantised to 1.5e-5); use
 *  hk_quat_cayley_step_c or _acc for small steps. */
void hk_quat_cayley_step(hk_real q[4], const hk_real w[3], hk_real h);
/** hk_quat_cayley_step with the step as a step-scaled coefficient (hk_coef_of(h) at init, h < 1 s
 *  in fixed point): the fixed build forms q + h q' in the Q31.32 accumulator and renormalises,
 *  which is the Cayley step's direction to O((h|w|)^3/16) per step, below the resolution for
 *  h|w| <= 0.1; the floating builds do exactly hk_quat_cayley_step. */
void hk_quat_cayley_step_c(hk_real q[4], const hk_real w[3], hk_coef h);

/** Step coefficients of hk_quat_cayley_step_acc (set once with hk_cayley_coef_init). */
typedef struct hk_cayley_coef {
  hk_real h;    /**< the step as hk_real (floating builds) */
  hk_coef hc;   /**< h as a step-scaled coefficient */
  hk_coef hh16; /**< -16 h^2, for the (1 - |c|^2) factor with w/16 (fixed: h < 0.25 s) */
} hk_cayley_coef;
/** Coefficients for the step h [s] (init time: double arithmetic). */
void hk_cayley_coef_init(hk_cayley_coef *c, double h);
/** The Cayley step on a quaternion held in state accumulators (hk_acc: Q31.32 in fixed point,
 *  the scalar itself in floating point), for a model that advances its state in its update and
 *  keeps the low bits itself: fixed point forms (1 - |c|^2) q + h q' in Q31.32 (the Cayley
 *  direction to O(|c|^4)), then scales it radially by the Newton factor (3 - q^T q)/2, so the
 *  rounding to Q15.16 never enters the direction; |w| <= 1e3 rad/s. Floating builds:
 *  hk_quat_cayley_step with c->h. */
void hk_quat_cayley_step_acc(hk_acc q[4], const hk_real w[3], const hk_cayley_coef *c);

#endif
