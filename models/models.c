/* models.c - the registry of model classes, made from models.def. */
#include "models.h"

#include <string.h>

#define HK_CLASS(n) extern const hk_model_class hk_##n##_class;
#include "models.def"
#undef HK_CLASS

const hk_model_class *const hk_model_classes[] = {
#define HK_CLASS(n) &hk_##n##_class,
#include "models.def"
#undef HK_CLASS
    NULL};

const int hk_model_class_count = (int)(sizeof hk_model_classes / sizeof hk_model_classes[0]) - 1;

const hk_model_class *hk_model_class_find(const char *name) {
  for (int i = 0; hk_model_classes[i]; i++)
    if (strcmp(hk_model_classes[i]->name, name) == 0) return hk_model_classes[i];
  return NULL;
}
