/* hk_plant.h - a plant: a named, ready-to-run system with nominal parameters.
 *
 * A plant builds its models and connections into a system, declares which integration methods
 * it supports in each scalar build (asking for another is refused at setup), and gives a
 * default method, step and initial inputs. The kernel knows no plant; plants live in models/.
 */
#ifndef HK_PLANT_H
#define HK_PLANT_H

#include <stdint.h>

#include "hk_system.h"

/** A plant descriptor (constant). */
typedef struct hk_plant {
  const char *name;          /**< e.g. "servo4" */
  const char *doc;           /**< one line */
  uint32_t methods[3];       /**< supported methods (HK_M masks) in the double, float, fixed builds */
  hk_method method;          /**< default method */
  double h;                  /**< default step [s] */
  double t_end;              /**< default duration [s] */
  hk_status (*build)(hk_system *s); /**< add models and connections (the system is cleared) */
  void (*defaults)(hk_system *s);   /**< set initial inputs after finalize (may be NULL) */
  const char *fixed_why;     /**< why the fixed build has no method (methods[2] == 0), or NULL */
} hk_plant;

/** Methods the plant supports in this build. */
uint32_t hk_plant_methods(const hk_plant *p);

/** Build, check the method and finalize; refusals are explained in s->msg. */
hk_status hk_plant_setup(const hk_plant *p, hk_system *s, hk_method m, double h, const hk_int_opts *opts,
                         hk_guard_policy policy);

#endif
