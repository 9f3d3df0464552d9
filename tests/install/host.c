/* A host of the installed libusolver.so, built against the installed usolver.h alone (by
 * test_install.sh, with pkg-config).
 *   host PREFIX                 the default engine (NULL model) is the shipped streaming model,
 *                               found inside PREFIX wherever it was moved; 20 frames, 20 poses
 *   host PREFIX MODEL           a window model, run by libusolver_window.so: poses come
 *   host PREFIX MODEL missing   without that module beside libusolver.so: a clear error */
#include <stdio.h>
#include <string.h>

#include "usolver.h"

int main(int argc, char** argv) {
  const usolver_api* api = usolver_get_api(USOLVER_ABI_VERSION);
  usolver_engine* engine = NULL;
  usolver_skeleton skeleton;
  usolver_pose pose;
  usolver_joint_pose joints[64];
  float positions[64 * 3];
  uint32_t markers, m;
  int frame, poses = 0;
  const char* model = argc > 2 ? argv[2] : NULL;
  usolver_result r;
  if (argc < 2 || !api) return 2;
  r = api->create(model, NULL, NULL, &engine);
  if (argc > 3) { /* the module is missing: refused, and the message says what to install */
    printf("host: %s\n", api->last_error());
    return r == USOLVER_ERROR_INPUT && strstr(api->last_error(), "libusolver_window.so") ? 0 : 1;
  }
  if (r != USOLVER_OK) {
    fprintf(stderr, "create: %s\n", api->last_error());
    return 1;
  }
  api->get_skeleton(engine, &skeleton);
  if (!model && (!strstr(skeleton.model, "usolver-cmu41-stream") || strncmp(skeleton.model, argv[1], strlen(argv[1])) != 0)) {
    fprintf(stderr, "the default model is %s, not the shipped one under %s\n", skeleton.model, argv[1]);
    return 1;
  }
  markers = api->marker_slot_count(engine);
  if (markers > 64) return 1;
  for (frame = 1; frame <= 20; ++frame) {
    usolver_marker_frame f;
    memset(&f, 0, sizeof f);
    for (m = 0; m < markers; ++m) {
      positions[3 * m] = (float)(m % 7) * 60.f + (float)frame;
      positions[3 * m + 1] = (float)(m / 7) * 40.f;
      positions[3 * m + 2] = 1000.f + (float)(m % 5) * 90.f;
    }
    f.subject = "host";
    f.frame_number = frame;
    f.marker_count = markers;
    f.positions_mm = positions;
    if (api->push_frame(engine, &f) != USOLVER_OK) return 1;
  }
  api->flush(engine);
  memset(&pose, 0, sizeof pose);
  pose.struct_size = sizeof pose;
  pose.joints = joints;
  pose.joint_capacity = 64;
  while (api->take_next_pose(engine, 0, &pose) == USOLVER_OK) ++poses;
  printf("host: %d poses of 20 frames from %s\n", poses, skeleton.model); /* valid until destroy */
  api->destroy(engine);
  return poses == 20 || (model && poses > 0) ? 0 : 1; /* a window model may skip (latest wins) */
}
