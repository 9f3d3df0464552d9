/* A host on a CPU that may lack the library's instructions (test_cpu_features runs it under an
   emulated older CPU): prints what create() returned and last_error. Built for the baseline
   x86-64, so that the host itself runs there. */
#include <stdio.h>

#include "usolver.h"

int main(void) {
  const usolver_api* api = usolver_get_api(USOLVER_ABI_VERSION);
  if (!api) {
    puts("usolver_get_api returned NULL");
    return 1;
  }
  usolver_options options;
  api->default_options(&options);
  options.solver = "cluster"; /* no model to load: the CPU is the only question */
  usolver_engine* engine = NULL;
  const usolver_result r = api->create(NULL, NULL, &options, &engine);
  printf("create %d: %s\n", (int)r, r == USOLVER_OK ? "ok" : api->last_error());
  api->destroy(engine);
  return 0;
}
