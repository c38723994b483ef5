/* backlash_util.c - the book's (3.119)/(3.128): the deadzone spring's init. */
#include "backlash/backlash_util.h"

#include "model_util.h"

hk_status hk_bl_spring_init(hk_bl_spring *g, double k, double delta, double d, double t_r, double *phi_b,
                            hk_msg *msg) {
  *phi_b = delta + t_r / k;
  hk_status st = hk_coef_check(&g->kb, k * *phi_b, "K*phi_b (= K delta + T_r)", msg);
  if (st == HK_OK) st = hk_coef_check(&g->dl, delta / *phi_b, "delta/phi_b", msg);
  if (st == HK_OK) st = hk_coef_check(&g->dm, d, "D", msg);
  return st;
}
