/* usolver.h - the usolver plugin's C ABI (libusolver.so).
 *
 * A host embeds the solver with one entry point: usolver_get_api(USOLVER_ABI_VERSION) returns a
 * table of functions, or NULL when this library cannot serve that ABI version. Only C types
 * cross the boundary and no C++ exception ever leaves it; a failing call returns a negative
 * usolver_result and usolver_last_error (via the table) says what was wrong.
 *
 * Units and frames: marker positions are millimetres in the capture's world frame W. Poses and
 * the skeleton come out in the output profile chosen at create():
 *   "raw"    mm, Z up, right-handed: W itself (+X forward, +Y left by convention)
 *   "unreal" cm, Z up, left-handed, X forward, Y right; joints parent-first (Live Link order)
 *   "unity"  m,  Y up, left-handed, Z forward, X right
 * Quaternions are unit, component order (w, x, y, z), rotating vectors from the joint frame into
 * its parent's frame (local) or into the profile's world frame (global).
 *
 * Threads: usolver_get_api and the table's version, default_options and last_error may be called
 * from any thread at any time. For one engine: push_frame from one thread at a time; take_*_pose,
 * flush, get_skeleton, get_counters and marker_slot from any threads, concurrently with
 * push_frame. destroy must not overlap any other call on that engine. The engine solves on its
 * own thread, created by create() and joined by destroy().
 */
#ifndef USOLVER_H
#define USOLVER_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* 2: usolver_pose and usolver_counters carry struct_size (set by the caller; they may grow at the
   end), usolver_counters gains source_restarts and subjects_refused, usolver_options max_subjects.
   A host built against ABI 1 still gets its own table from usolver_get_api(1). */
#define USOLVER_ABI_VERSION 3u
#define USOLVER_SUBJECT_CAPACITY 64 /* bytes, including the terminating NUL */
#define USOLVER_REASON_CAPACITY 256 /* bytes, including the terminating NUL */

typedef enum usolver_result {
  USOLVER_OK = 0,
  USOLVER_NO_POSE = 1,             /* an expected non-event: no new pose (yet) */
  USOLVER_ERROR_ARGUMENT = -1,     /* a null pointer, a bad count, an unknown name */
  USOLVER_ERROR_INPUT = -2,        /* a model, marker profile or actor file it cannot use */
  USOLVER_ERROR_MODEL = -2,        /* the same code, by the name of its commonest cause */
  USOLVER_ERROR_CAPACITY = -3,     /* the caller's joint arrays are too small */
  USOLVER_ERROR_INTERNAL = -4,     /* anything else (e.g. out of memory) */
  USOLVER_ERROR_CPU = -5           /* the library was built for instructions this CPU lacks
                                      (every call of the table fails so; last_error names them) */
} usolver_result;

typedef enum usolver_marker_validity {
  USOLVER_MARKER_VALID = 0,
  USOLVER_MARKER_OCCLUDED = 1,
  USOLVER_MARKER_MISSING = 2
} usolver_marker_validity;

typedef struct usolver_engine usolver_engine; /* opaque */

typedef struct usolver_options {
  uint32_t struct_size;          /* sizeof(usolver_options); default_options sets it */
  const char* solver;            /* "usolver" (the network, default), "usolver-actor" (the streaming model
                                    conditioned on each subject's actor; model_path NULL = the shipped
                                    usolver-cmu41-actor), "ik" (the kinematic fit; model_path: a model
                                    file whose skeleton and markers it uses) or "cluster" */
  const char* marker_profile;    /* the cluster solver's marker profile JSON; NULL = shipped */
  int32_t threads;               /* LibTorch threads of a window network solver, 1..64; default 1 */
  int32_t lookahead_frames;      /* solve frame newest - k; default 0 (causal); a streaming
                                    (causal) model ignores it and solves every frame */
  int32_t frames_in_flight;      /* frames pushed but not yet solved before pushes are skipped,
                                    1..65536; default 512 */
  int32_t poses_queued;          /* solved poses kept for take_next_pose; the oldest goes; 1..65536;
                                    default 256 */
  /* ABI 2 */
  int32_t max_subjects;          /* subjects solved at once, 1..1024; frames of further subjects are
                                    refused and counted (subjects_refused); default 16 */
  /* ABI 3 */
  int32_t online_calibration;    /* 1 (default): calibrate each subject's actor from its stream (a
                                    first estimate after 3 s, refined every 10 s; the ik solver
                                    solves with it, and each new actor's bones make a new skeleton
                                    version); 0: off */
  float calibration_freeze_s;    /* > 0: a subject's calibration stops refining after this many seconds
                                    of its stream (frozen); default 0: refined while it runs */
  float subject_timeout_s;       /* a subject with no frame for this many seconds is dropped and its slot
                                    given back (counted in subjects_dropped); default 5; 0 = never */
  float max_marker_distance_mm;  /* a marker farther than this from the origin is treated as missing
                                    (counted in out_of_range); default 20000 (20 m); 0 = no limit */
  /* ABI 3, appended after its first release, whose struct ended here (64 bytes on LP64, the last 4
     padding): what follows is read only when struct_size reaches past it, else keeps its default */
  int32_t reserved;              /* not read: keeps the fields below clear of that padding */
  int32_t calibration_nice;      /* the online calibration thread's nice value, 0..19: its share of a
                                    busy core; default 5 (docs/stage-network.md) */
  int32_t refine_with_actor;     /* 1 (default): once a subject has an actor (calibrated or set), a
                                    network's pose is refined onto each frame's markers on that actor;
                                    0: only made rigid on its bones where the network put it */
} usolver_options;

/* SMPTE timecode of a frame; rate_num / rate_den frames per second (e.g. 30000/1001); subframe
   counts capture frames within one timecode frame when the capture runs faster than it. */
typedef struct usolver_timecode {
  uint8_t hours, minutes, seconds, frames;
  uint16_t subframe, subframes_per_frame;
  uint32_t rate_num, rate_den;
  uint8_t drop_frame;            /* 1 = drop-frame timecode */
} usolver_timecode;

typedef struct usolver_marker_frame {
  const char* subject;           /* NUL-terminated, shorter than USOLVER_SUBJECT_CAPACITY */
  int64_t frame_number;          /* source frame number; gaps and repeats are detected from it */
  uint64_t capture_time_ns;      /* host clock (CLOCK_REALTIME) ns since the Unix epoch; 0 = unknown */
  uint64_t receive_time_ns;      /* same clock, when the host got the frame; 0 = now */
  uint32_t marker_count;
  const char* const* names;      /* marker_count labels ("subject:" prefix allowed); NULL = the
                                    engine's slot order (marker_slot), marker_count must match */
  const float* positions_mm;     /* marker_count * 3: x, y, z in mm, world frame W */
  const uint8_t* validity;       /* marker_count usolver_marker_validity; NULL = all valid */
  const usolver_timecode* timecode; /* NULL = none */
} usolver_marker_frame;

typedef struct usolver_joint_pose {
  float local_rotation[4];       /* w, x, y, z: joint frame -> parent joint frame (root: -> world) */
  float local_translation[3];    /* profile length unit, joint origin in the parent joint frame */
  float global_rotation[4];      /* w, x, y, z: joint frame -> world */
  float global_translation[3];   /* profile length unit, joint origin in the world frame */
} usolver_joint_pose;

typedef struct usolver_pose {
  uint32_t struct_size;          /* sizeof(usolver_pose), set by the caller; newer versions only append */
  /* Filled by take_*_pose. */
  char subject[USOLVER_SUBJECT_CAPACITY];
  int64_t frame_number;          /* the source frame this pose is for */
  uint64_t capture_time_ns;      /* copied from the frame */
  uint64_t receive_time_ns;      /* of the newest frame in the window that was solved */
  uint64_t solve_start_ns;       /* host clock when the solve began */
  uint32_t lookahead_frames;
  uint8_t has_timecode;          /* 1 when the frame carried one */
  usolver_timecode timecode;
  float quality;                 /* 0..1: fraction of the solver's markers observed */
  uint32_t joint_count;
  /* Set by the caller: arrays of joint_capacity entries (confidence may be NULL). */
  uint32_t joint_capacity;
  usolver_joint_pose* joints;
  float* confidence;             /* per joint, 0 (guessed) .. 1 (well observed) */
  /* ABI 3, filled when struct_size holds it */
  uint64_t skeleton_version;     /* of the subject's skeleton (get_subject_skeleton) this pose indexes into */
} usolver_pose;

typedef struct usolver_skeleton {
  /* Pointers stay valid until destroy. */
  uint32_t joint_count;
  const char* const* joint_names; /* joint_count names (ASF bone names) */
  const int16_t* parents;         /* joint_count parent indices, -1 for the root */
  const float* rest_offsets;      /* joint_count * 3: joint origin in the parent frame at rest, length_unit */
  const char* profile;            /* "raw", "unreal" or "unity" */
  const char* length_unit;        /* "mm", "cm" or "m" */
  const char* up_axis;            /* "Z" or "Y" */
  const char* handedness;         /* "right" or "left" */
  const char* solver;             /* e.g. "usolver" */
  const char* model;              /* the model or profile file the solver runs */
  int32_t window_frames;          /* T: frames the solver looks at */
} usolver_skeleton;

typedef struct usolver_counters {
  uint32_t struct_size;          /* sizeof(usolver_counters), set by the caller; newer versions only append */
  uint64_t frames_in, poses_solved, poses_unread, duplicates, dropped, skipped, solve_failures,
      unknown_labels, duplicate_labels, non_finite, rejected_frames;
  uint64_t source_restarts;      /* a subject's frame numbers jumped a window (T frames) or more,
                                    ahead or back: a new take, a replay loop, a corrupt number */
  uint64_t subjects_refused;     /* frames of subjects beyond options.max_subjects */
  /* ABI 3, filled when struct_size holds it */
  uint64_t subjects_dropped;     /* subjects silent for options.subject_timeout_s, dropped: their slots
                                    are free again, their state (window, stream, actor) is gone */
  uint64_t out_of_range;         /* markers farther than options.max_marker_distance_mm from the
                                    origin, treated as missing */
} usolver_counters;

/* Where a subject's actor calibration stands (ABI 3). */
typedef enum usolver_calibration_state {
  USOLVER_CALIBRATION_NONE = 0,        /* none: online calibration off, or the subject not seen yet */
  USOLVER_CALIBRATION_COLLECTING = 1,  /* keeping frames for the first estimate */
  USOLVER_CALIBRATION_CALIBRATED = 2,  /* an actor calibrated from the stream; still refined */
  USOLVER_CALIBRATION_FROZEN = 3,      /* calibrated, no longer refined */
  USOLVER_CALIBRATION_GIVEN = 4,       /* an actor file was given (set_actor) */
  USOLVER_CALIBRATION_REJECTED = 5     /* no plausible actor from the stream yet; reason says why */
} usolver_calibration_state;

typedef struct usolver_calibration {
  uint32_t struct_size;          /* sizeof(usolver_calibration), set by the caller */
  int32_t state;                 /* usolver_calibration_state */
  uint32_t updates;              /* actors calibrated from the stream so far */
  float rms_mm;                  /* marker residual of the newest one */
  float seconds;                 /* of stream it was calibrated on */
  /* ABI 3, filled when struct_size holds it */
  char reason[USOLVER_REASON_CAPACITY]; /* why the last calibration was refused (NUL-terminated, cut
                                           to fit); "" when it was not */
} usolver_calibration;

typedef struct usolver_api {
  uint32_t abi_version;          /* USOLVER_ABI_VERSION this table implements */
  uint32_t struct_size;          /* sizeof(usolver_api) of the library; newer versions only append */

  const char* (*version)(void);  /* library version, e.g. "0.1.0" */
  void (*default_options)(usolver_options* out);
  /* model_path NULL = the shipped streaming model (causal: solves every frame as it arrives);
     output_profile NULL = "raw"; options NULL = defaults. */
  usolver_result (*create)(const char* model_path, const char* output_profile,
                           const usolver_options* options, usolver_engine** out);
  void (*destroy)(usolver_engine* engine); /* NULL is allowed */

  /* Copies the frame and queues it for solving. Missing, occluded, unknown and NaN markers
     are fine (unobserved); a malformed frame is USOLVER_ERROR_ARGUMENT and counted. Once the
     engine's solve thread has stopped on an error, push_frame and flush return
     USOLVER_ERROR_INTERNAL: destroy the engine and create another. */
  usolver_result (*push_frame)(usolver_engine* engine, const usolver_marker_frame* frame);
  /* The oldest untaken pose, waiting up to timeout_ms (0 = do not wait): USOLVER_OK or USOLVER_NO_POSE. */
  usolver_result (*take_next_pose)(usolver_engine* engine, int32_t timeout_ms, usolver_pose* out);
  /* The newest untaken pose of `subject`; older untaken ones of that subject are discarded. */
  usolver_result (*take_latest_pose)(usolver_engine* engine, const char* subject, usolver_pose* out);
  /* Returns once every frame pushed so far is solved or counted as skipped. */
  usolver_result (*flush)(usolver_engine* engine);

  usolver_result (*get_skeleton)(const usolver_engine* engine, usolver_skeleton* out);
  uint32_t (*marker_slot_count)(const usolver_engine* engine);
  const char* (*marker_slot)(const usolver_engine* engine, uint32_t slot); /* NULL if out of range */
  usolver_result (*get_counters)(const usolver_engine* engine, usolver_counters* out);

  /* The calling thread's last error message ("" if none); valid until its next failing call. */
  const char* (*last_error)(void);

  /* ABI 3: actors (docs/data.md). `subject`'s skeleton: its actor's bones once it has one; the
     pointers stay valid until the next call for that subject or destroy. */
  usolver_result (*get_subject_skeleton)(usolver_engine* engine, const char* subject, usolver_skeleton* out);
  usolver_result (*get_calibration)(const usolver_engine* engine, const char* subject, usolver_calibration* out);
  /* Stops refining `subject`'s calibration (it keeps its newest actor); USOLVER_ERROR_ARGUMENT
     when the engine has not seen the subject. */
  usolver_result (*freeze_calibration)(usolver_engine* engine, const char* subject);
  /* Solves `subject` with the actor file at actor_path (usolver-calibrate) from its next frame;
     a bad or mismatched file is USOLVER_ERROR_MODEL (= USOLVER_ERROR_INPUT), named in last_error. */
  usolver_result (*set_actor)(usolver_engine* engine, const char* subject, const char* actor_path);
} usolver_api;

#if defined(_WIN32)
#define USOLVER_EXPORT __declspec(dllexport)
#else
#define USOLVER_EXPORT __attribute__((visibility("default")))
#endif

/* The library's only exported symbol. NULL when abi_version is not one it implements (1, 2 and
   3: an ABI 1 table writes ABI 1's usolver_counters, without struct_size; an ABI 2 table ends
   before get_subject_skeleton). */
USOLVER_EXPORT const usolver_api* usolver_get_api(uint32_t abi_version);

#ifdef __cplusplus
}
#endif

#endif /* USOLVER_H */
