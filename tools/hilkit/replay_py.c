/* replay_py.c - hilkit replay plot|report|mcap: exec the Python side (tools/replay/hk_replay.py)
 * with the project's Python environment (tools/pyenv.sh: matplotlib, plotly, mcap, LCM's
 * bindings) and the generated LCM Python types on PYTHONPATH.
 *
 * The interpreter: $HK_PYENV/bin/python, else HK_SOURCE_DIR/build/pyenv/bin/python (the
 * default of tools/pyenv.sh); when neither is there the user is told to run tools/pyenv.sh.
 * The generated types (ports/lcm, target hk_lcm_py): $HK_LCM_PYTHONPATH, else found relative
 * to this executable, <build>/tools/hilkit/hilkit -> <build>/ports/lcm/gen/py, so every build
 * directory uses its own types and no build path is compiled in. */
#define _POSIX_C_SOURCE 200809L
#include "replay.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#ifndef HK_SOURCE_DIR
#define HK_SOURCE_DIR "."
#endif

/* Most arguments passed on (plot takes a few signals; anything beyond is refused). */
#define HK_RPY_MAX_ARGS 256
/* Paths: fixed buffers, a path that does not fit is refused. */
#define HK_RPY_PATH 4096

/* fmt into buf; 0 when it fits */
static int hk_rpy_path(char *buf, const char *a, const char *b) {
  int n = snprintf(buf, HK_RPY_PATH, "%s%s", a, b);
  return (n < 0 || n >= HK_RPY_PATH) ? -1 : 0;
}

static int hk_rpy_exists(const char *p, int want_exec) {
  struct stat st;
  if (stat(p, &st) != 0) return 0;
  return want_exec ? access(p, X_OK) == 0 : 1;
}

/* the directory of the generated Python types relative to /proc/self/exe; 0 when found */
static int hk_rpy_types_near_exe(char *out) {
  char exe[HK_RPY_PATH];
  ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n <= 0) return -1;
  exe[n] = '\0';
  char *slash = strrchr(exe, '/');
  if (!slash) return -1;
  *slash = '\0';
  if (hk_rpy_path(out, exe, "/../../ports/lcm/gen/py") != 0) return -1;
  char probe[HK_RPY_PATH];
  if (hk_rpy_path(probe, out, "/hilkit/__init__.py") != 0) return -1;
  return hk_rpy_exists(probe, 0) ? 0 : -1;
}

int hk_replay_py(const char *cmd, int argc, char **argv) {
  static char python[HK_RPY_PATH], script[HK_RPY_PATH], types[HK_RPY_PATH], pypath[2 * HK_RPY_PATH + 2];
  static char *args[HK_RPY_MAX_ARGS + 4];
  const char *env = getenv("HK_PYENV");
  if (env && *env) {
    if (hk_rpy_path(python, env, "/bin/python") != 0 || !hk_rpy_exists(python, 1)) {
      fprintf(stderr, "hilkit replay %s: HK_PYENV=%s has no bin/python: run tools/pyenv.sh \"$HK_PYENV\" "
              "(makes the Python environment with matplotlib, plotly and mcap)\n", cmd, env);
      return 2;
    }
  } else if (hk_rpy_path(python, HK_SOURCE_DIR, "/build/pyenv/bin/python") != 0 || !hk_rpy_exists(python, 1)) {
    fprintf(stderr, "hilkit replay %s: no Python environment (neither $HK_PYENV nor %s/build/pyenv):\n"
            "  run %s/tools/pyenv.sh (makes it with matplotlib, plotly, mcap and LCM's bindings)\n",
            cmd, HK_SOURCE_DIR, HK_SOURCE_DIR);
    return 2;
  }
  if (hk_rpy_path(script, HK_SOURCE_DIR, "/tools/replay/hk_replay.py") != 0 || !hk_rpy_exists(script, 0)) {
    fprintf(stderr, "hilkit replay %s: %s/tools/replay/hk_replay.py is missing\n", cmd, HK_SOURCE_DIR);
    return 2;
  }
  const char *tenv = getenv("HK_LCM_PYTHONPATH");
  if (tenv && *tenv) {
    if (hk_rpy_path(types, tenv, "") != 0) return 2;
  } else if (hk_rpy_types_near_exe(types) != 0) {
    fprintf(stderr, "hilkit replay %s: the generated LCM Python types are not beside this hilkit "
            "(<build>/ports/lcm/gen/py): build the target hk_lcm_py, or set HK_LCM_PYTHONPATH\n", cmd);
    return 2;
  }
  const char *old = getenv("PYTHONPATH");
  int n = (old && *old) ? snprintf(pypath, sizeof pypath, "%s:%s", types, old)
                        : snprintf(pypath, sizeof pypath, "%s", types);
  if (n < 0 || (size_t)n >= sizeof pypath || setenv("PYTHONPATH", pypath, 1) != 0) {
    fprintf(stderr, "hilkit replay %s: PYTHONPATH too long\n", cmd);
    return 2;
  }
  if (argc > HK_RPY_MAX_ARGS) {
    fprintf(stderr, "hilkit replay %s: more than %d arguments\n", cmd, HK_RPY_MAX_ARGS);
    return 2;
  }
  int k = 0;
  args[k++] = python;
  args[k++] = script;
  args[k++] = (char *)(uintptr_t)cmd; /* execv's argv is char *const[]; cmd is not written */
  for (int i = 0; i < argc; i++) args[k++] = argv[i];
  args[k] = NULL;
  fflush(NULL);
  execv(python, args);
  fprintf(stderr, "hilkit replay %s: cannot run %s: %s\n", cmd, python, strerror(errno));
  return 2;
}
