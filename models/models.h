/* models.h - the model library's classes, found by name (models.def: the one list). */
#ifndef HK_MODELS_H
#define HK_MODELS_H

#include "hk_model.h"

/** Every model class of the library, in models.def order, NULL-terminated. */
extern const hk_model_class *const hk_model_classes[];

/** Number of classes in hk_model_classes. */
extern const int hk_model_class_count;

/** Class by name (its .name, e.g. "dc_motor"), or NULL. */
const hk_model_class *hk_model_class_find(const char *name);

#endif
