#include <stdio.h>

#include "commands.h"
#include "susp_version.h"

int susp_cmd_version(susp_ctx *ctx, int argc, char **argv) {
  (void)argc;
  (void)argv;
  if (susp_ctx_rank(ctx) != 0) return 0;
  printf("susp %s\n", SUSP_VERSION_STRING);
  printf("git: %s\n", SUSP_GIT_HASH);
  printf("build: %s\n", SUSP_BUILD_FLAGS);
  char names[256];
  susp_backend_built_names(names, sizeof names); /* the registry's built rows, each name once */
  printf("backends: %s\n", names);
  return 0;
}
