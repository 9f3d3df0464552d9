/* The plugin's C ABI, driven from C exactly as a host would: compiled as C99 against usolver.h
 * alone and linked to libusolver.so. argv[1]: a scratch folder, argv[2]: a streaming model.
 * Exits non-zero on the first failed check, naming it. */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "usolver.h"

static int failures = 0;
#define CHECK(cond)                                                              \
  do {                                                                           \
    if (!(cond)) {                                                               \
      fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond);  \
      ++failures;                                                                \
    }                                                                            \
  } while (0)

#define MAX_MARKERS 64
#define MAX_JOINTS 64

static float positions[MAX_MARKERS * 3];

/* A marker cloud 1 m up that drifts 1 mm per frame along +X. */
static void fill_positions(uint32_t markers, int frame) {
  uint32_t m;
  for (m = 0; m < markers; ++m) {
    positions[3 * m] = (float)(m % 7) * 60.f + (float)frame;
    positions[3 * m + 1] = (float)(m / 7) * 40.f;
    positions[3 * m + 2] = 1000.f + (float)(m % 5) * 90.f;
  }
}

/* create with these options, and destroy what it made: its result. */
static usolver_result create_and_destroy(const usolver_api* api, const usolver_options* options) {
  usolver_engine* engine = NULL;
  const usolver_result r = api->create(NULL, "raw", options, &engine);
  if (engine) api->destroy(engine);
  return r;
}

static usolver_marker_frame slot_frame(uint32_t markers, int frame) {
  usolver_marker_frame f;
  memset(&f, 0, sizeof f);
  f.subject = "Bastian";
  f.frame_number = frame;
  f.capture_time_ns = 1700000000000000000ull + (uint64_t)frame;
  f.marker_count = markers;
  f.names = NULL; /* the engine's slot order */
  f.positions_mm = positions;
  fill_positions(markers, frame);
  return f;
}

int main(int argc, char** argv) {
  const usolver_api* api;
  usolver_engine* engine = NULL;
  usolver_skeleton skeleton;
  usolver_counters counters;
  usolver_pose pose;
  usolver_joint_pose joints[MAX_JOINTS];
  float confidence[MAX_JOINTS];
  usolver_options options;
  char bad_model[1024];
  uint32_t markers, j;
  int frame, poses = 0;
  int64_t last_frame = 0;
  FILE* f;

  if (argc < 2) {
    fprintf(stderr, "usage: test_c_api SCRATCH_DIR\n");
    return 2;
  }

  /* Compatibility is checked at load time through the versioned table. */
  CHECK(usolver_get_api(USOLVER_ABI_VERSION + 1) == NULL);
  api = usolver_get_api(USOLVER_ABI_VERSION);
  if (!api) {
    fprintf(stderr, "no ABI version %u\n", USOLVER_ABI_VERSION);
    return 1;
  }
  CHECK(api->abi_version == USOLVER_ABI_VERSION);
  CHECK(api->struct_size >= sizeof(usolver_api));
  CHECK(strlen(api->version()) > 0);

  /* Bad arguments and files are a result code and a message, never a crash. */
  CHECK(api->create(NULL, "blender", NULL, &engine) == USOLVER_ERROR_ARGUMENT);
  CHECK(engine == NULL);
  CHECK(strstr(api->last_error(), "blender") != NULL);
  snprintf(bad_model, sizeof bad_model, "%s/not_a_model.safetensors", argv[1]);
  f = fopen(bad_model, "wb");
  CHECK(f != NULL);
  if (f) {
    fputs("this is not a model", f);
    fclose(f);
  }
  CHECK(api->create(bad_model, "raw", NULL, &engine) == USOLVER_ERROR_INPUT);
  CHECK(strstr(api->last_error(), "not_a_model.safetensors") != NULL);
  api->default_options(&options);
  CHECK(options.calibration_nice == 5); /* online calibration's share of a busy core */
  CHECK(options.refine_with_actor == 1); /* a network's pose refined onto the markers on the actor */
  options.solver = "magic";
  CHECK(api->create(NULL, "raw", &options, &engine) == USOLVER_ERROR_ARGUMENT);
  options.struct_size = 4;
  options.solver = "usolver";
  CHECK(api->create(NULL, "raw", &options, &engine) == USOLVER_ERROR_ARGUMENT);

  /* Limits a stage would pick: wild sizes are refused up front, not allocated (2,000 threads
     and 2^31 - 1 queue slots were once accepted). */
  {
    const int32_t too_big[3] = {2000, 2147483647, 2147483647};
    int k;
    for (k = 0; k < 7; ++k) {
      api->default_options(&options);
      options.solver = "cluster";
      if (k == 0) options.threads = too_big[0];
      if (k == 1) options.frames_in_flight = too_big[1];
      if (k == 2) options.poses_queued = too_big[2];
      if (k == 3) options.max_subjects = 0;
      if (k == 4) options.calibration_nice = -1; /* a negative nice would need privileges */
      if (k == 5) options.calibration_nice = 20;
      if (k == 6) options.refine_with_actor = 2;
      CHECK(api->create(NULL, "raw", &options, &engine) == USOLVER_ERROR_ARGUMENT);
      CHECK(strstr(api->last_error(), "expected") != NULL);
      CHECK(engine == NULL);
    }
  }

  /* A host built against ABI 3's first header: its options end where `reserved` is (the padding
     of its 64 bytes, whatever that holds); what lies past its struct_size is not read. */
  api->default_options(&options);
  options.solver = "cluster";
  options.struct_size = (uint32_t)offsetof(usolver_options, calibration_nice);
  options.reserved = -1;
  options.calibration_nice = -1; /* would be refused, were it read */
  options.refine_with_actor = -1;
  CHECK(create_and_destroy(api, &options) == USOLVER_OK);
  /* ... and one built before refine_with_actor: its nice value is read, the switch keeps its default. */
  options.struct_size = (uint32_t)offsetof(usolver_options, refine_with_actor);
  options.calibration_nice = 5;
  CHECK(create_and_destroy(api, &options) == USOLVER_OK);
  options.struct_size = sizeof(usolver_options);
  options.refine_with_actor = 0;
  CHECK(create_and_destroy(api, &options) == USOLVER_OK);

  /* A host built against ABI 1 is still served: its options end before max_subjects and its
     counters have no struct_size (11 totals); nothing past them is written. */
  {
    const usolver_api* v1 = usolver_get_api(1);
    uint64_t v1_counters[12];
    CHECK(v1 != NULL && v1->abi_version == 1);
    if (v1) {
      v1->default_options(&options);
      options.struct_size = (uint32_t)offsetof(usolver_options, max_subjects);
      options.solver = "cluster";
      CHECK(v1->create(NULL, "raw", &options, &engine) == USOLVER_OK);
      markers = v1->marker_slot_count(engine);
      if (engine && markers <= MAX_MARKERS) {
        usolver_marker_frame mf = slot_frame(markers, 1);
        CHECK(v1->push_frame(engine, &mf) == USOLVER_OK);
        mf.subject = ""; /* a subject has a name */
        CHECK(v1->push_frame(engine, &mf) == USOLVER_ERROR_ARGUMENT);
        CHECK(strstr(v1->last_error(), "subject is empty") != NULL);
        CHECK(v1->flush(engine) == USOLVER_OK);
        {
          /* ABI 1's usolver_pose: no struct_size; subject first, then frame_number. */
          struct {
            char subject[USOLVER_SUBJECT_CAPACITY];
            int64_t frame_number;
            uint64_t capture_time_ns, receive_time_ns, solve_start_ns;
            uint32_t lookahead_frames;
            uint8_t has_timecode;
            usolver_timecode timecode;
            float quality;
            uint32_t joint_count, joint_capacity;
            usolver_joint_pose* joints;
            float* confidence;
          } old_pose;
          memset(&old_pose, 0, sizeof old_pose);
          old_pose.joints = joints;
          old_pose.joint_capacity = MAX_JOINTS;
          CHECK(v1->take_next_pose(engine, 1000, (usolver_pose*)(void*)&old_pose) == USOLVER_OK);
          CHECK(strcmp(old_pose.subject, "Bastian") == 0);
          CHECK(old_pose.frame_number == 1);
          CHECK(old_pose.joint_count > 0 && old_pose.joint_count <= MAX_JOINTS);
        }
        memset(v1_counters, 0xab, sizeof v1_counters);
        CHECK(v1->get_counters(engine, (usolver_counters*)(void*)v1_counters) == USOLVER_OK);
        CHECK(v1_counters[0] == 1);  /* frames_in: the refused frame is counted as rejected instead */
        CHECK(v1_counters[10] == 1); /* rejected_frames */
        CHECK(v1_counters[11] == 0xababababababababull);
      }
      v1->destroy(engine);
      engine = NULL;
    }
  }

  /* The shipped (streaming) network, poses in the Unreal profile. */
  CHECK(api->create(NULL, "unreal", NULL, &engine) == USOLVER_OK);
  if (!engine) {
    fprintf(stderr, "create failed: %s\n", api->last_error());
    return 1;
  }
  CHECK(api->get_skeleton(engine, &skeleton) == USOLVER_OK);
  CHECK(strcmp(skeleton.profile, "unreal") == 0);
  CHECK(strstr(skeleton.model, "usolver-cmu41-stream") != NULL); /* NULL = the streaming model */
  CHECK(strcmp(skeleton.length_unit, "cm") == 0);
  CHECK(strcmp(skeleton.handedness, "left") == 0);
  CHECK(skeleton.joint_count > 1 && skeleton.joint_count <= MAX_JOINTS);
  CHECK(skeleton.parents[0] == -1);
  for (j = 1; j < skeleton.joint_count; ++j) CHECK(skeleton.parents[j] >= 0 && skeleton.parents[j] < (int16_t)j);
  markers = api->marker_slot_count(engine);
  CHECK(markers > 0 && markers <= MAX_MARKERS);
  CHECK(api->marker_slot(engine, 0) != NULL);
  CHECK(api->marker_slot(engine, markers) == NULL);

  memset(&pose, 0, sizeof pose);
  pose.joints = joints;
  pose.confidence = confidence;
  pose.joint_capacity = MAX_JOINTS;
  CHECK(api->take_next_pose(engine, 0, &pose) == USOLVER_ERROR_ARGUMENT); /* struct_size not set */
  CHECK(strstr(api->last_error(), "struct_size") != NULL);
  pose.struct_size = sizeof pose;
  pose.joint_capacity = 1; /* too small: refused before a pose is taken */
  CHECK(api->take_next_pose(engine, 0, &pose) == USOLVER_ERROR_CAPACITY);
  pose.joint_capacity = MAX_JOINTS;

  for (frame = 1; frame <= 40; ++frame) {
    usolver_marker_frame mf = slot_frame(markers, frame);
    CHECK(api->push_frame(engine, &mf) == USOLVER_OK);
  }
  CHECK(api->flush(engine) == USOLVER_OK);
  while (api->take_next_pose(engine, 0, &pose) == USOLVER_OK) {
    ++poses;
    CHECK(pose.frame_number > last_frame);
    last_frame = pose.frame_number;
    CHECK(strcmp(pose.subject, "Bastian") == 0);
    CHECK(pose.joint_count == skeleton.joint_count);
    for (j = 0; j < pose.joint_count; ++j) {
      const float* q = pose.joints[j].global_rotation;
      CHECK(isfinite(pose.joints[j].global_translation[0]));
      CHECK(fabsf(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] - 1.f) < 1e-3f);
    }
  }
  CHECK(poses > 0);
  CHECK(last_frame == 40); /* latest wins: the newest frame is always solved */
  CHECK(api->take_latest_pose(engine, "Bastian", &pose) == USOLVER_NO_POSE);

  /* Malformed frames are refused and counted; the engine goes on. */
  {
    usolver_marker_frame mf = slot_frame(markers, 41);
    uint8_t validity[MAX_MARKERS];
    const char* names[2] = {"LFHD", "RBAC-1"};
    mf.positions_mm = NULL;
    CHECK(api->push_frame(engine, &mf) == USOLVER_ERROR_ARGUMENT);
    CHECK(strstr(api->last_error(), "positions_mm") != NULL);
    mf = slot_frame(markers, 41);
    memset(validity, 0, sizeof validity);
    validity[3] = 7;
    mf.validity = validity;
    CHECK(api->push_frame(engine, &mf) == USOLVER_ERROR_ARGUMENT);
    mf = slot_frame(markers, 41);
    mf.marker_count = markers - 1; /* slot order needs every slot */
    CHECK(api->push_frame(engine, &mf) == USOLVER_ERROR_ARGUMENT);
    /* NaN coordinates and unknown labels are data, not errors. */
    mf = slot_frame(markers, 41);
    positions[0] = NAN;
    CHECK(api->push_frame(engine, &mf) == USOLVER_OK);
    mf = slot_frame(2, 42);
    mf.names = names;
    CHECK(api->push_frame(engine, &mf) == USOLVER_OK);
  }
  CHECK(api->flush(engine) == USOLVER_OK);
  CHECK(api->take_latest_pose(engine, "Bastian", &pose) == USOLVER_OK);
  CHECK(pose.frame_number == 42);
  counters.struct_size = sizeof counters;
  CHECK(api->get_counters(engine, &counters) == USOLVER_OK);
  CHECK(counters.frames_in == 42);
  CHECK(counters.rejected_frames == 3);
  CHECK(counters.non_finite == 1);
  CHECK(counters.unknown_labels == 1);

  /* ABI 3, actors: a subject's calibration state and skeleton; a bad actor file is
     USOLVER_ERROR_MODEL naming the file; freezing a subject never seen is an argument error. */
  {
    usolver_calibration cal;
    usolver_skeleton own;
    memset(&cal, 0, sizeof cal);
    CHECK(api->get_calibration(engine, "Bastian", &cal) == USOLVER_ERROR_ARGUMENT); /* struct_size */
    cal.struct_size = sizeof cal;
    CHECK(api->get_calibration(engine, "Bastian", &cal) == USOLVER_OK);
    CHECK(cal.state == USOLVER_CALIBRATION_COLLECTING); /* 42 frames: not yet the 3 s of a first estimate */
    CHECK(api->get_calibration(engine, "Nobody", &cal) == USOLVER_OK);
    CHECK(cal.state == USOLVER_CALIBRATION_NONE);
    CHECK(api->freeze_calibration(engine, "Nobody") == USOLVER_ERROR_ARGUMENT);
    CHECK(api->freeze_calibration(engine, "Bastian") == USOLVER_OK);
    CHECK(api->get_calibration(engine, "Bastian", &cal) == USOLVER_OK);
    CHECK(cal.state == USOLVER_CALIBRATION_FROZEN);
    CHECK(api->get_subject_skeleton(engine, "Bastian", &own) == USOLVER_OK);
    CHECK(own.joint_count == skeleton.joint_count);
    CHECK(api->set_actor(engine, "Bastian", bad_model) == USOLVER_ERROR_MODEL);
    CHECK(strstr(api->last_error(), "not_a_model.safetensors") != NULL);
    CHECK(pose.skeleton_version != 0);
    /* An ABI 2 host's table ends before these, and its pose before skeleton_version. */
    CHECK(usolver_get_api(2) != NULL && usolver_get_api(2)->struct_size == offsetof(usolver_api, get_subject_skeleton));
  }
  api->destroy(engine);
  api->destroy(NULL);

  /* A streaming model (argv[2]): every frame pushed gets its own pose, in order, none skipped. */
  api->default_options(&options);
  options.lookahead_frames = 2; /* ignored: the model is causal */
  engine = NULL;
  CHECK(api->create(argv[2], "raw", &options, &engine) == USOLVER_OK);
  if (!engine) {
    fprintf(stderr, "create failed: %s\n", api->last_error());
    return 1;
  }
  for (frame = 1; frame <= 40; ++frame) {
    usolver_marker_frame mf = slot_frame(markers, frame);
    CHECK(api->push_frame(engine, &mf) == USOLVER_OK);
  }
  CHECK(api->flush(engine) == USOLVER_OK);
  poses = 0;
  while (api->take_next_pose(engine, 0, &pose) == USOLVER_OK) {
    ++poses;
    CHECK(pose.frame_number == poses);
    CHECK(pose.lookahead_frames == 0);
  }
  CHECK(poses == 40);
  counters.struct_size = 8; /* not a usolver_counters */
  CHECK(api->get_counters(engine, &counters) == USOLVER_ERROR_ARGUMENT);
  counters.struct_size = sizeof counters;
  CHECK(api->get_counters(engine, &counters) == USOLVER_OK);
  CHECK(counters.struct_size == sizeof counters);
  CHECK(counters.frames_in == 40 && counters.poses_solved == 40);
  CHECK(counters.skipped == 0);
  CHECK(counters.source_restarts == 0 && counters.subjects_refused == 0);
  CHECK(counters.subjects_dropped == 0);
  /* A host built before subjects_dropped: its shorter counters are filled as far as they go. */
  {
    usolver_counters older;
    memset(&older, 0xAB, sizeof older);
    older.struct_size = (uint32_t)offsetof(usolver_counters, subjects_dropped);
    CHECK(api->get_counters(engine, &older) == USOLVER_OK);
    CHECK(older.frames_in == 40);
    CHECK(older.subjects_dropped == 0xABABABABABABABABull); /* past its struct_size: untouched */
  }
  CHECK(options.subject_timeout_s == 5.0f);
  api->destroy(engine);

  /* The classical solver behind the same ABI. */
  api->default_options(&options);
  options.solver = "cluster";
  engine = NULL;
  CHECK(api->create(NULL, "unity", &options, &engine) == USOLVER_OK);
  CHECK(api->get_skeleton(engine, &skeleton) == USOLVER_OK);
  CHECK(strcmp(skeleton.solver, "cluster") == 0);
  CHECK(strcmp(skeleton.up_axis, "Y") == 0);
  api->destroy(engine);

  if (failures) fprintf(stderr, "%d checks failed\n", failures);
  else printf("all C ABI checks passed\n");
  return failures ? 1 : 0;
}
