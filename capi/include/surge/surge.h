/* Surge C API: particles (LiquidFun's model) coupled to Box2D 2.4 rigid bodies, from C and
 * every language that can call C. C99 and C++ compatible; every name has the surge_ prefix.
 *
 * Model. A world (surge_world_id) owns a particle system and a Box2D world joined by the
 * Surge bridge; the C user never sees a C++ or Box2D type. Particles, particle groups,
 * bodies and fixtures belong to a world and are named by small handles passed by value.
 *
 * Handles. Every handle is a slot plus a generation; the all-zero handle is the null handle
 * and is never valid. A handle goes stale when its object is destroyed (or its world is):
 * every call taking a stale handle returns SURGE_ERROR_INVALID_HANDLE, never crashes.
 * Particle, group, body and fixture handles are only meaningful with the world that made them.
 *
 * Defs. Objects are created from defs (surge_world_def, surge_body_def, ...). Always start
 * from surge_default_*_def() and change fields: the default def carries an internal cookie,
 * and a def that was not made by it (for example a zero-initialised struct) is refused with
 * SURGE_ERROR_INVALID_ARGUMENT. Defs are read during the call only; pointers inside a def
 * (vertices, positions) are not kept.
 *
 * Errors. Every call that can fail returns a surge_status; on failure nothing has changed,
 * and surge_last_error() says why, naming the argument at fault (for example
 * "surge_body_create: def.position: must be finite"). No C++ exception crosses this API,
 * and misuse (null pointers, stale handles, NaN or infinite numbers, degenerate shapes, a
 * call during a step or from inside a query callback) is reported, never asserted on:
 * Box2D's own asserts are never reached. Outputs are written only on success.
 *
 * Getters. A getter writes its result to *out. Like every call on a world, it fails with
 * SURGE_ERROR_INVALID_HANDLE for a stale world or object, SURGE_ERROR_INVALID_ARGUMENT for a
 * NULL out, and SURGE_ERROR_INVALID_STATE while the world steps; a call that changes the
 * world also fails with SURGE_ERROR_INVALID_STATE inside one of its query callbacks.
 *
 * Zero-copy arrays. surge_particles_get_* return pointers into the world's own
 * structure-of-arrays storage. They stay valid until the next call that changes the world's
 * particles (create, destroy, step, set position/velocity/flags, set radius) or destroys the
 * world; the engine reorders particles every step, so an array index names a particle only
 * until then (use handles to follow a particle).
 *
 * Threads. A world may be used by one thread at a time; different worlds may be used from
 * different threads at once. A world runs its own step on surge_world_def.thread_count
 * worker threads, and results are bit-identical for every thread count. surge_last_error()
 * is per thread.
 *
 * Units: metre, second, kilogram, radian. Masses and inertias are per metre of depth.
 */
#ifndef SURGE_SURGE_H
#define SURGE_SURGE_H

#include <stddef.h>
#include <stdint.h>
#ifndef __cplusplus
#include <stdbool.h>
#endif

#include "surge/surge_version.h"

#if defined(_WIN32) && !defined(SURGE_C_STATIC)
#if defined(SURGE_C_BUILDING)
#define SURGE_API __declspec(dllexport)
#else
#define SURGE_API __declspec(dllimport)
#endif
#elif defined(__GNUC__)
#define SURGE_API __attribute__((visibility("default")))
#else
#define SURGE_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* ==== Status, errors, version ============================================================ */

/** Result of every call that can fail. Values 0 to 5 are those of surge::ErrorCode
 *  (surge/error.h); values from 100 are failures of the C layer itself. */
typedef enum surge_status {
  SURGE_OK = 0,
  SURGE_ERROR_INVALID_ARGUMENT = 1,  /**< A value out of its documented range, a null pointer, a bad def. */
  SURGE_ERROR_INVALID_SHAPE = 2,     /**< Degenerate, non-convex, too small or too many vertices. */
  SURGE_ERROR_CAPACITY_EXCEEDED = 3, /**< More particles than surge_particle_system_def.max_count. */
  SURGE_ERROR_INVALID_HANDLE = 4,    /**< A null, stale or foreign handle (world, particle, group, body, fixture). */
  SURGE_ERROR_INVALID_STATE = 5,     /**< Not allowed now: during a step, inside a query callback, ... */
  SURGE_ERROR_OUT_OF_MEMORY = 100,   /**< An allocation failed; nothing changed. */
  SURGE_ERROR_INTERNAL = 101         /**< An unexpected failure inside Surge (a bug: please report it). */
} surge_status;

/** The message of the last failed call on this thread, naming the function and the argument
 *  at fault; "" after a call that succeeded. Never NULL. The string is owned by Surge and
 *  valid until the next Surge call on this thread. Thread-safe (per thread). */
SURGE_API const char* surge_last_error(void);

/** The name of a status ("SURGE_ERROR_INVALID_HANDLE"); "unknown status" for other values.
 *  Static storage (valid for the program's lifetime). Thread-safe. */
SURGE_API const char* surge_status_name(surge_status status);

/** The library's version. */
typedef struct surge_version {
  int32_t major;
  int32_t minor;
  int32_t patch;
} surge_version;

/** The version of the library that is linked (compare with SURGE_VERSION_* of the header you
 *  compiled against; world creation checks it for you). Thread-safe. */
SURGE_API surge_version surge_get_version(void);

/* ==== Value types ======================================================================== */

/** A 2D vector (metre, or m/s for velocities). Same layout as surge::Vec2 and b2Vec2. */
typedef struct surge_vec2 {
  float x;
  float y;
} surge_vec2;

/** A colour, 8 bits per channel. */
typedef struct surge_color {
  uint8_t r, g, b, a;
} surge_color;

/** A rigid transform: rotation by angle (radian) about the origin, then translation (metre). */
typedef struct surge_transform {
  surge_vec2 position;
  float angle;
} surge_transform;

/** An axis-aligned box in world coordinates (metre); lower <= upper componentwise. */
typedef struct surge_aabb {
  surge_vec2 lower;
  surge_vec2 upper;
} surge_aabb;

/* ==== Handles ============================================================================ */

/** A world. Null: {0, 0}. */
typedef struct surge_world_id {
  uint32_t slot;
  uint32_t generation; /**< 0 only for the null handle. */
} surge_world_id;

/** A particle's stable identity (surge::ParticleHandle): slot in the world's handle table,
 *  not the particle's current array index (see surge_particle_get_index). Null: {0, 0}. */
typedef struct surge_particle_id {
  uint32_t slot;
  uint32_t generation;
} surge_particle_id;

/** A particle group (surge::GroupHandle). Null: {0, 0}. */
typedef struct surge_group_id {
  uint32_t slot;
  uint32_t generation;
} surge_group_id;

/** A rigid body. Null: {0, 0}. */
typedef struct surge_body_id {
  uint32_t slot;
  uint32_t generation;
} surge_body_id;

/** A fixture (a shape attached to a body). Null: {0, 0}. */
typedef struct surge_fixture_id {
  uint32_t slot;
  uint32_t generation;
} surge_fixture_id;

/* ==== Limits ============================================================================= */

/* The ranges Surge accepts (surge/limits.h explains them): within them every product a step
 * forms stays finite in float; a value beyond one is SURGE_ERROR_INVALID_ARGUMENT. */
#define SURGE_MIN_RADIUS 1e-6f       /**< Particle radius (metre). */
#define SURGE_MAX_RADIUS 1e3f
#define SURGE_MIN_DENSITY 1e-6f      /**< Particle density (kg/m^2). */
#define SURGE_MAX_DENSITY 1e6f
#define SURGE_MAX_STRENGTH 1e4f      /**< Every strength, a group's too. */
#define SURGE_MIN_TIME_STEP 1e-6f    /**< A step's time (second); 0 does nothing. */
#define SURGE_MAX_TIME_STEP 1e3f
#define SURGE_MAX_SPEED 1e8f         /**< Any velocity given to a particle (m/s). */
#define SURGE_MAX_ACCELERATION 1e8f  /**< |gravity| x |gravity_scale| (m/s^2). */
#define SURGE_GRID_EXTENT 1073741824.0f /**< Positions within +-2^30 diameters of the origin. */

/* ==== Flags ============================================================================== */

/* Particle flags (LiquidFun's bit values). A particle with no flag is water. Every flag acts;
 * a combination that could do nothing (a barrier or reactive particle that cannot be paired)
 * is refused (SURGE_ERROR_INVALID_ARGUMENT, naming the flag) rather than accepted as plain water. */
#define SURGE_PARTICLE_WATER 0u
#define SURGE_PARTICLE_ZOMBIE (1u << 1) /**< Removed at the start of the next step. */
#define SURGE_PARTICLE_WALL (1u << 2)   /**< Never moves (zero velocity, infinite mass). */
#define SURGE_PARTICLE_SPRING (1u << 3)
#define SURGE_PARTICLE_ELASTIC (1u << 4)
#define SURGE_PARTICLE_VISCOUS (1u << 5)
#define SURGE_PARTICLE_POWDER (1u << 6)
#define SURGE_PARTICLE_TENSILE (1u << 7)
#define SURGE_PARTICLE_COLOR_MIXING (1u << 8)
#define SURGE_PARTICLE_DESTRUCTION_LISTENER (1u << 9) /**< Reported when destroyed (C++ takeDestructionEvents). */
#define SURGE_PARTICLE_BARRIER (1u << 10) /**< Stops other groups' particles passing between its group's pairs (groups only). */
#define SURGE_PARTICLE_STATIC_PRESSURE (1u << 11)
#define SURGE_PARTICLE_REACTIVE (1u << 12) /**< Pairs and triads with what it touches, once (needs spring, elastic or wall). */
#define SURGE_PARTICLE_REPULSIVE (1u << 13)
/** Reports begin/end contacts with fixtures (surge_world_get_contact_events). */
#define SURGE_PARTICLE_FIXTURE_CONTACT_LISTENER (1u << 14)
#define SURGE_PARTICLE_PARTICLE_CONTACT_LISTENER (1u << 15) /**< Its particle contacts are reported (C++ particleContactsBegun). */
/** Asks surge_world_def.fixture_filter whether to touch each fixture. */
#define SURGE_PARTICLE_FIXTURE_CONTACT_FILTER (1u << 16)
#define SURGE_PARTICLE_PARTICLE_CONTACT_FILTER (1u << 17) /**< Its contacts are asked of surge_world_set_particle_contact_filter's fn. */

/* Particle group flags. */
#define SURGE_GROUP_SOLID (1u << 0)
#define SURGE_GROUP_RIGID (1u << 1)
#define SURGE_GROUP_CAN_BE_EMPTY (1u << 2) /**< Keep the group when its last particle goes. */

/* ==== Shapes ============================================================================= */

/** The kind of a surge_shape. 0 is not a shape type, so a zeroed shape is refused. */
typedef enum surge_shape_type {
  SURGE_SHAPE_CIRCLE = 1,  /**< Filled disc: center, radius. */
  SURGE_SHAPE_BOX = 2,     /**< Filled rectangle: half_width, half_height, center, angle. */
  SURGE_SHAPE_POLYGON = 3, /**< Filled convex polygon: vertices (>= 3; at most 8 for a fixture). */
  SURGE_SHAPE_EDGE = 4,    /**< Segment: vertices (exactly 2). Not filled. */
  SURGE_SHAPE_CHAIN = 5    /**< Polyline: vertices (>= 2, >= 3 for a loop), loop. Not filled. */
} surge_shape_type;

/** A shape in local coordinates (metre), for particle groups, for destroying particles in a
 *  region, and for fixtures. Fields not used by `type` are ignored. `vertices` is borrowed
 *  for the duration of the call only. Polygons may wind either way; they must be convex.
 *  Fixtures need Box2D-sized features: box sides, edge and chain segments and polygon
 *  vertex spacing of at least Box2D's linear slop (0.005 m). */
typedef struct surge_shape {
  surge_shape_type type;
  surge_vec2 center;             /**< Circle or box centre (metre). */
  float radius;                  /**< Circle radius (metre), > 0. */
  float half_width, half_height; /**< Box half extents (metre), > 0. */
  float angle;                   /**< Box rotation about its centre (radian). */
  const surge_vec2* vertices;    /**< Polygon, edge or chain vertices (metre). */
  uint32_t vertex_count;
  bool loop; /**< Chain only: the last vertex joins the first (do not repeat it). */
} surge_shape;

/* ==== World ============================================================================== */

/** The particle system's parameters (surge::ParticleSystemDef, LiquidFun's names and
 *  defaults). Part of surge_world_def; the world's gravity and thread count are in
 *  surge_world_def. Strengths are dimensionless, within [0, SURGE_MAX_STRENGTH]. */
typedef struct surge_particle_system_def {
  float radius;               /**< Particle radius (metre); within [SURGE_MIN_RADIUS, SURGE_MAX_RADIUS]. */
  float density;              /**< Mass per area (kg/m^2); within [SURGE_MIN_DENSITY, SURGE_MAX_DENSITY]. */
  float gravity_scale;        /**< Multiplies gravity for the particles; see SURGE_MAX_ACCELERATION. */
  uint32_t max_count;         /**< Particle capacity; 0 means the most (2^31 - 64). */
  bool destroy_by_age;        /**< Particles with a lifetime are destroyed when it runs out. */
  float lifetime_granularity; /**< Lifetime resolution (second); > 0. */
  float pressure_strength;
  float damping_strength;
  float elastic_strength;
  float spring_strength;
  float viscous_strength;
  float surface_tension_pressure_strength;
  float surface_tension_normal_strength;
  float repulsive_strength;
  float powder_strength;
  float ejection_strength;
  float static_pressure_strength;
  float static_pressure_relaxation;
  int32_t static_pressure_iterations; /**< >= 0. */
  float color_mixing_strength;
  float body_contact_offset; /**< In [0, 1); default 0 (LiquidFun); see surge_apply_preset. */
  bool enable_sleep;           /**< Default false: the whole system sleeps once its particles stay still (surge::ParticleSystemDef::enableSleep). */
  float linear_sleep_tolerance;  /**< m/s, > 0: still means a root-mean-square speed below it ... */
  float max_sleep_speed;         /**< m/s, > 0: ... and the fastest particle below this. */
  float angular_sleep_tolerance; /**< rad/s, > 0: a body turning faster wakes the particles. */
  float time_to_sleep;           /**< s, >= 0: how long they must stay still. */
} surge_particle_system_def;

/** Sets of particle system values (surge::ModelPreset). */
typedef enum surge_model_preset {
  SURGE_PRESET_LIQUIDFUN = 0,      /**< LiquidFun's defaults. */
  SURGE_PRESET_ACCURATE_WATER = 1, /**< Water that keeps its volume at rest and floats bodies at Archimedes' depth. */
} surge_model_preset;

/** Writes the preset's values into `def` (pressure_strength and body_contact_offset; the
 *  other fields stay). SURGE_ERROR_INVALID_ARGUMENT for a NULL def or an unknown preset. */
SURGE_API surge_status surge_apply_preset(surge_particle_system_def* def, int32_t preset);

/** Box2D collision filter bits (b2Filter). */
typedef struct surge_filter {
  uint16_t category_bits; /**< Default 0x0001. */
  uint16_t mask_bits;     /**< Default 0xFFFF. */
  int16_t group_index;    /**< Default 0. */
} surge_filter;

/** Per-particle fixture filter, asked for particles with SURGE_PARTICLE_FIXTURE_CONTACT_FILTER:
 *  return false to ignore `fixture` for the particle at `particle_index` (its index in this
 *  substep's order; the arrays cannot be read during a step). Called during surge_world_step
 *  from the world's worker threads, possibly at the same time: it must be thread-safe and
 *  must not call Surge on this world (such calls return SURGE_ERROR_INVALID_STATE). */
typedef bool surge_fixture_filter_fn(void* context, surge_fixture_id fixture, uint32_t particle_index);

/** Everything a world is created from. Start from surge_default_world_def(). */
typedef struct surge_world_def {
  surge_vec2 gravity;          /**< m/s^2, for bodies and particles; default (0, -10). */
  int32_t velocity_iterations; /**< Box2D velocity iterations, >= 1; default 8. */
  int32_t position_iterations; /**< Box2D position iterations, >= 1; default 3. */
  int32_t
      particle_iterations; /**< Particle substeps per step, [0, 1024]; 0 (default) is LiquidFun's recommended count. */
  int32_t thread_count;    /**< Worker threads, [1, 256]; default 1. Results do not depend on it. */
  bool allow_sleeping;     /**< Box2D body sleeping; default true. */
  bool continuous_physics; /**< Box2D continuous collision between bodies; default true. */
  surge_particle_system_def particle_system;
  surge_filter particle_filter;            /**< Category, mask and group of every particle against fixtures. */
  bool strict_contact_check;               /**< LiquidFun's strictContactCheck; default false. */
  surge_fixture_filter_fn* fixture_filter; /**< Optional (NULL by default); see surge_fixture_filter_fn. */
  void* fixture_filter_context;            /**< Passed to fixture_filter; not owned. */
  int32_t internal_value;                  /**< Cookie set by surge_default_world_def(); do not change. */
} surge_world_def;

/** A world def with Surge's and Box2D's defaults. Thread-safe. */
SURGE_API surge_world_def surge_default_world_def(void);

/** Creates a world (use surge_world_create, which passes the header's version).
 *  `header_version` is the SURGE_VERSION the caller was compiled with: a library of another
 *  major version, or (before 1.0) another minor version, or an older minor version, is
 *  refused with SURGE_ERROR_INVALID_STATE. Writes the new world to *out.
 *  Errors: INVALID_ARGUMENT (NULL def or out, a def not from surge_default_world_def(), a
 *  field out of range, named in the message). Thread-safe. */
SURGE_API surge_status surge_world_create_with_version(const surge_world_def* def, int32_t header_version,
                                                       surge_world_id* out);

/** Creates a world, checking that this header and the linked library match. */
static inline surge_status surge_world_create(const surge_world_def* def, surge_world_id* out) {
  return surge_world_create_with_version(def, SURGE_VERSION, out);
}

/** Destroys a world and everything in it; its handle and every handle of its objects go
 *  stale, and every array it returned becomes invalid. Errors: INVALID_HANDLE, INVALID_STATE
 *  (during its step or inside one of its query callbacks). Thread-safe with respect to
 *  other worlds; the world itself must not be in use on another thread. */
SURGE_API surge_status surge_world_destroy(surge_world_id world);

/** True while `world` names a live world. Never fails. Thread-safe. */
SURGE_API bool surge_world_is_valid(surge_world_id world);

/** Advances by `time_step` seconds (finite, >= 0): the particle step in the world's particle
 *  iterations, coupled to the bodies, then the Box2D step. Contact events of this step are
 *  then ready (surge_world_get_contact_events). On failure (a bad step, a body the particles
 *  cannot be coupled to) nothing has moved. Errors: INVALID_HANDLE, INVALID_ARGUMENT,
 *  INVALID_STATE (during its step or a query callback). */
SURGE_API surge_status surge_world_step(surge_world_id world, float time_step);

/** Pauses the particles (LiquidFun's SetPaused): while paused, surge_world_step steps the
 *  bodies only, and the particles neither move nor touch them. */
SURGE_API surge_status surge_world_set_particles_paused(surge_world_id world, bool paused);
SURGE_API surge_status surge_world_get_particles_paused(surge_world_id world, bool* out);
/** Sleep (surge_particle_system_def.enable_sleep): whether the particles are asleep (a step
 *  then moves the bodies only), and a way to wake them; any change to the particles does. */
SURGE_API surge_status surge_world_get_particles_asleep(surge_world_id world, bool* out);
SURGE_API surge_status surge_world_wake_particles(surge_world_id world);

/** Gravity for bodies and particles (m/s^2, finite). */
SURGE_API surge_status surge_world_set_gravity(surge_world_id world, surge_vec2 gravity);
/** Gravity now (m/s^2). */
SURGE_API surge_status surge_world_get_gravity(surge_world_id world, surge_vec2* out);

/** Iterations of later steps: Box2D velocity and position iterations (>= 1) and particle
 *  substeps ([0, 1024], 0 for LiquidFun's recommended count). */
SURGE_API surge_status surge_world_set_iterations(surge_world_id world, int32_t velocity_iterations,
                                                  int32_t position_iterations, int32_t particle_iterations);
/** Any output pointer may be NULL (that value is not written). */
SURGE_API surge_status surge_world_get_iterations(surge_world_id world, int32_t* velocity_iterations,
                                                  int32_t* position_iterations, int32_t* particle_iterations);

/** Worker threads ([1, 256]) from the next step; results do not depend on it. */
SURGE_API surge_status surge_world_set_thread_count(surge_world_id world, int32_t thread_count);
/** Worker threads of the next step. */
SURGE_API surge_status surge_world_get_thread_count(surge_world_id world, int32_t* out);

/** Particle radius (metre, > 0, finite) from now on (ParticleSystem::setRadius). */
SURGE_API surge_status surge_world_set_particle_radius(surge_world_id world, float radius);
/** Particle damping strength (finite, >= 0). */
SURGE_API surge_status surge_world_set_particle_damping(surge_world_id world, float damping_strength);
/** Multiplier of gravity for the particles (finite). */
SURGE_API surge_status surge_world_set_particle_gravity_scale(surge_world_id world, float gravity_scale);
/** The widest SIMD kernels (true, the default) or their scalar instantiation (false); both
 *  give bit-identical results. Ignored in a build without SIMD. */
SURGE_API surge_status surge_world_set_simd_enabled(surge_world_id world, bool enabled);
/** Whether SIMD kernels run (false in a build without SIMD). */
SURGE_API surge_status surge_world_get_simd_enabled(surge_world_id world, bool* out);
/** The kernel widths (float lanes) this library and CPU can run, 1 (scalar) first, rising:
 *  on x86-64 4 (SSE2), 8 (AVX2), 16 (AVX-512) as the CPU has them. Writes min(count,
 *  capacity) widths to `out` (may be NULL when capacity is 0) and their number to *count. */
SURGE_API surge_status surge_simd_widths(uint32_t* out, uint32_t capacity, uint32_t* count);
/** Runs the kernels of `lanes` lanes, one of surge_simd_widths() (ParticleSystem::
 *  setSimdWidth); every width gives the same bits. A new world runs the widest, or the
 *  width in the environment variable SURGE_SIMD_WIDTH when it is set. */
SURGE_API surge_status surge_world_set_simd_width(surge_world_id world, uint32_t lanes);
SURGE_API surge_status surge_world_get_simd_width(surge_world_id world, uint32_t* out);
/** The particle system's parameters now (the def it was created with and later changes). */
SURGE_API surge_status surge_world_get_particle_system_def(surge_world_id world, surge_particle_system_def* out);
/** Simulated time (second) of the particle system. */
SURGE_API surge_status surge_world_get_time(surge_world_id world, double* out);

/** LiquidFun's recommended particle iterations for a step (what particle_iterations 0 uses):
 *  clamp(ceil(sqrt(|g| / (0.01 radius)) * time_step), 1, 8). Errors: INVALID_ARGUMENT for
 *  NULL out or non-finite input. Thread-safe. */
SURGE_API surge_status surge_recommended_particle_iterations(surge_vec2 gravity, float radius, float time_step,
                                                             int32_t* out);

/* ---- Counts, state hash -------------------------------------------------------------------- */

/** Live particles (zombies included until the next step removes them). */
SURGE_API surge_status surge_world_get_particle_count(surge_world_id world, uint32_t* out);
/** Live particle groups. */
SURGE_API surge_status surge_world_get_group_count(surge_world_id world, uint32_t* out);
/** Bodies in the world. */
SURGE_API surge_status surge_world_get_body_count(surge_world_id world, uint32_t* out);

/** The fingerprint the determinism tests use (`surge run` prints it as state_hash): FNV-1a
 *  over every particle (handle, position, velocity bits, in handle order) and every body
 *  (position, angle, velocities, in Box2D's body list order). Equal hashes: same bits. */
SURGE_API surge_status surge_world_get_state_hash(surge_world_id world, uint64_t* out);
/** The same over the particles only. */
SURGE_API surge_status surge_world_get_particle_state_hash(surge_world_id world, uint64_t* out);

/* ---- Step profile -------------------------------------------------------------------------- */

/** Figures of the last step. */
typedef struct surge_step_profile {
  double total_milliseconds; /**< Whole step (ms, wall time). */
  uint32_t substeps;
  uint64_t contact_count;      /**< Particle-particle contacts in the last substep. */
  uint64_t body_contact_count; /**< Particle-body contacts in the last substep. */
  uint32_t tile_count;
  uint32_t incremental_sorts; /**< Substeps whose sort only moved the particles that changed cell. */
  uint32_t particle_count;
  uint32_t awake_particles;    /**< After the step (all of them without sleep). */
  uint32_t sleeping_particles; /**< After the step; a sleeping system's step runs no stage. */
} surge_step_profile;

/** One stage's figures in the last step. */
typedef struct surge_stage_figures {
  const char* name;    /**< Static storage (valid for the program's lifetime). */
  double milliseconds; /**< Wall time (ms), summed over the step's substeps. */
  uint32_t runs;       /**< Times it ran (0 for a stage the scene did not need). */
} surge_stage_figures;

/** Totals of the last step (all zero before the first). */
SURGE_API surge_status surge_world_get_profile(surge_world_id world, surge_step_profile* out);

/** The number of stages of a step. Stages are added as the engine grows: look them up by
 *  name, do not store indices across versions. Thread-safe. */
SURGE_API uint32_t surge_stage_count(void);
/** The name of stage `index` in pipeline order ("cellKeys", "sort", "contacts", ...), or NULL
 *  if index >= surge_stage_count(). Static storage. Thread-safe. */
SURGE_API const char* surge_stage_name(uint32_t index);
/** The last step's figures of stage `stage_index`. Errors: INVALID_ARGUMENT for an index out
 *  of range. */
SURGE_API surge_status surge_world_get_stage_figures(surge_world_id world, uint32_t stage_index,
                                                     surge_stage_figures* out);
/** The same by stage name. Errors: INVALID_ARGUMENT for a name that is not a stage. */
SURGE_API surge_status surge_world_get_stage_figures_by_name(surge_world_id world, const char* name,
                                                             surge_stage_figures* out);

/* ==== Particles ========================================================================== */

/** One particle to create. Start from surge_default_particle_def(). */
typedef struct surge_particle_def {
  uint32_t flags;      /**< SURGE_PARTICLE_* bits. */
  surge_vec2 position; /**< metre, finite. */
  surge_vec2 velocity; /**< m/s, finite. */
  surge_color color;
  uintptr_t user_data;    /**< Opaque to Surge. */
  float lifetime;         /**< second; 0 means forever; >= 0 and finite. */
  surge_group_id group;   /**< Group to join, or null. */
  int32_t internal_value; /**< Cookie set by surge_default_particle_def(); do not change. */
} surge_particle_def;

/** A particle def with the C++ API's defaults (water at the origin, at rest, forever). Thread-safe. */
SURGE_API surge_particle_def surge_default_particle_def(void);

/** Creates one particle; writes its handle to *out (may be NULL). Errors: INVALID_HANDLE
 *  (world, def.group), INVALID_ARGUMENT (NULL or foreign def, non-finite position or
 *  velocity, unknown flags, negative lifetime), CAPACITY_EXCEEDED, INVALID_STATE. */
SURGE_API surge_status surge_particle_create(surge_world_id world, const surge_particle_def* def,
                                             surge_particle_id* out);

/** Many particles sharing flags, colour, user data and lifetime. */
typedef struct surge_particle_batch_def {
  uint32_t flags;
  const surge_vec2* positions;  /**< `count` positions (metre); borrowed for the call. */
  const surge_vec2* velocities; /**< NULL (all zero) or `count` velocities (m/s). */
  uint32_t count;
  surge_color color;
  uintptr_t user_data;
  float lifetime;
  surge_group_id group;
  int32_t internal_value; /**< Cookie set by surge_default_particle_batch_def(). */
} surge_particle_batch_def;

/** A batch def with no positions yet. Thread-safe. */
SURGE_API surge_particle_batch_def surge_default_particle_batch_def(void);

/** Creates def->count particles at once, all or nothing. `ids_out` is NULL or has room for
 *  def->count handles (written in position order). Errors as surge_particle_create. */
SURGE_API surge_status surge_particles_create(surge_world_id world, const surge_particle_batch_def* def,
                                              surge_particle_id* ids_out);

/** Marks a particle for removal at the start of the next step (it becomes a zombie and stays
 *  valid until then). Errors: INVALID_HANDLE, INVALID_STATE. */
SURGE_API surge_status surge_particle_destroy(surge_world_id world, surge_particle_id particle);

/** Removes now every particle whose centre lies inside `shape` placed by `transform`; their
 *  handles go stale. Writes the count to *destroyed_count (may be NULL). Edges and chains
 *  contain nothing. Errors: INVALID_SHAPE, INVALID_ARGUMENT (non-finite transform). */
SURGE_API surge_status surge_particles_destroy_in_shape(surge_world_id world, const surge_shape* shape,
                                                        surge_transform transform, uint32_t* destroyed_count);

/** True while `particle` names a live particle of `world` (false also for a world that is
 *  stepping). Never fails. */
SURGE_API bool surge_particle_is_valid(surge_world_id world, surge_particle_id particle);

/** Current array index of a particle (valid until the particles next change). */
SURGE_API surge_status surge_particle_get_index(surge_world_id world, surge_particle_id particle, uint32_t* out);
/** Handle of the particle now at array index `index`. Errors: INVALID_ARGUMENT if
 *  index >= particle count. */
SURGE_API surge_status surge_particle_at_index(surge_world_id world, uint32_t index, surge_particle_id* out);

/** A particle's position (metre). */
SURGE_API surge_status surge_particle_get_position(surge_world_id world, surge_particle_id particle, surge_vec2* out);
/** Moves a particle (metre, finite). */
SURGE_API surge_status surge_particle_set_position(surge_world_id world, surge_particle_id particle,
                                                   surge_vec2 position);
/** A particle's velocity (m/s). */
SURGE_API surge_status surge_particle_get_velocity(surge_world_id world, surge_particle_id particle, surge_vec2* out);
/** Sets a particle's velocity (m/s, finite). */
SURGE_API surge_status surge_particle_set_velocity(surge_world_id world, surge_particle_id particle,
                                                   surge_vec2 velocity);
/** A force (N, finite) on the particle during the next step: its velocity changes by
 *  force x dt / mass at the step's start (mass: density x (0.75 diameter)^2; walls do not
 *  move). Forces add up until that step. Beyond SURGE_MAX_ACCELERATION x mass: refused. */
SURGE_API surge_status surge_particle_apply_force(surge_world_id world, surge_particle_id particle, surge_vec2 force);
/** Changes the particle's velocity now by impulse / mass (N s, finite; beyond
 *  SURGE_MAX_SPEED x mass: refused). */
SURGE_API surge_status surge_particle_apply_linear_impulse(surge_world_id world, surge_particle_id particle,
                                                           surge_vec2 impulse);
/** A particle's SURGE_PARTICLE_* flags (SURGE_PARTICLE_ZOMBIE once destroyed, until the next step). */
SURGE_API surge_status surge_particle_get_flags(surge_world_id world, surge_particle_id particle, uint32_t* out);
/** Replaces a particle's flags. Errors: INVALID_ARGUMENT for unknown bits. */
SURGE_API surge_status surge_particle_set_flags(surge_world_id world, surge_particle_id particle, uint32_t flags);
/** A particle's colour (it changes only through SURGE_PARTICLE_COLOR_MIXING). */
SURGE_API surge_status surge_particle_get_color(surge_world_id world, surge_particle_id particle, surge_color* out);
/** The user data the particle was created with. */
SURGE_API surge_status surge_particle_get_user_data(surge_world_id world, surge_particle_id particle, uintptr_t* out);
/** Lifetime left (second); 0 for a particle that lives forever. */
SURGE_API surge_status surge_particle_get_lifetime(surge_world_id world, surge_particle_id particle, float* out);

/* ---- Zero-copy arrays ---------------------------------------------------------------------- */
/* Each points into the world's storage, one element per particle in array-index order, and
 * stays valid until the next call that changes the particles (create, destroy, step, set
 * position / velocity / flags / radius) or destroys the world. `data` may be NULL when
 * count is 0. Read-only: never write through these pointers. */

typedef struct surge_float_array {
  const float* data;
  uint32_t count;
} surge_float_array;

typedef struct surge_uint32_array {
  const uint32_t* data;
  uint32_t count;
} surge_uint32_array;

typedef struct surge_int32_array {
  const int32_t* data;
  uint32_t count;
} surge_int32_array;

typedef struct surge_uintptr_array {
  const uintptr_t* data;
  uint32_t count;
} surge_uintptr_array;

typedef struct surge_color_array {
  const surge_color* data;
  uint32_t count;
} surge_color_array;

/** Positions (metre) as two arrays, x and y. Either output may be NULL. */
SURGE_API surge_status surge_particles_get_positions(surge_world_id world, surge_float_array* x, surge_float_array* y);
/** Velocities (m/s) as two arrays. Either output may be NULL. */
SURGE_API surge_status surge_particles_get_velocities(surge_world_id world, surge_float_array* x, surge_float_array* y);
/** SURGE_PARTICLE_* flags of each particle. */
SURGE_API surge_status surge_particles_get_flags(surge_world_id world, surge_uint32_array* out);
/** Colour of each particle. */
SURGE_API surge_status surge_particles_get_colors(surge_world_id world, surge_color_array* out);
/** Sum of each particle's contact weights in the last substep (dimensionless). */
SURGE_API surge_status surge_particles_get_weights(surge_world_id world, surge_float_array* out);
/** User data of each particle. */
SURGE_API surge_status surge_particles_get_user_data(surge_world_id world, surge_uintptr_array* out);
/** Group slot of each particle (surge_group_id.slot), or -1 for none. */
SURGE_API surge_status surge_particles_get_group_slots(surge_world_id world, surge_int32_array* out);

/** Particle-particle contacts of the last substep (array indices as they are now, valid like
 *  the zero-copy arrays). A copy held by the world, made by this call: for inspection and
 *  tests, not the hot path. */
typedef struct surge_particle_contacts {
  const uint32_t* a;
  const uint32_t* b;
  const float* weight;
  const float* normal_x;
  const float* normal_y; /**< Unit normal from a to b. */
  uint32_t count;
} surge_particle_contacts;

/** Copies the last substep's contacts into the world and points *out at them (valid until the next call that changes
 * the particles, or the next surge_world_get_particle_contacts). */
SURGE_API surge_status surge_world_get_particle_contacts(surge_world_id world, surge_particle_contacts* out);

/** Spring pairs (made for groups with SURGE_PARTICLE_SPRING), zero copy. */
typedef struct surge_particle_pairs {
  const uint32_t* a;
  const uint32_t* b;
  const float* rest_length; /**< metre. */
  const float* strength;
  uint32_t count;
} surge_particle_pairs;

/** The spring pairs, zero copy (valid like the particle arrays). */
SURGE_API surge_status surge_world_get_particle_pairs(surge_world_id world, surge_particle_pairs* out);

/** Elastic triads (made for groups with SURGE_PARTICLE_ELASTIC), zero copy, in no set order (a step may sort them for its solve). */
typedef struct surge_particle_triads {
  const uint32_t* a;
  const uint32_t* b;
  const uint32_t* c;
  const float* strength;
  uint32_t count;
} surge_particle_triads;

/** The elastic triads, zero copy (valid like the particle arrays). */
SURGE_API surge_status surge_world_get_particle_triads(surge_world_id world, surge_particle_triads* out);

/* ==== Particle groups ==================================================================== */

/** A particle group: particles on a world-aligned lattice filling `shape` (circle, box,
 *  polygon) or stroking it (edge, chain), or at explicit local `positions` when shape is NULL.
 *  Start from surge_default_group_def(). */
typedef struct surge_group_def {
  uint32_t flags;             /**< SURGE_PARTICLE_* bits of every particle. */
  uint32_t group_flags;       /**< SURGE_GROUP_* bits. */
  surge_vec2 position;        /**< Group origin (metre). */
  float angle;                /**< radian. */
  surge_vec2 linear_velocity; /**< m/s at the origin. */
  float angular_velocity;     /**< rad/s about the origin. */
  surge_color color;
  float strength; /**< Cohesion of pairs and triads; >= 0; default 1. */
  float stride;   /**< Lattice pitch (metre); 0 means 0.75 diameter. */
  float lifetime; /**< second; 0 means forever. */
  uintptr_t user_data;
  const surge_shape* shape;    /**< Borrowed for the call; NULL to use positions. */
  const surge_vec2* positions; /**< position_count local positions (metre), used when shape is NULL. */
  uint32_t position_count;
  int32_t internal_value; /**< Cookie set by surge_default_group_def(). */
} surge_group_def;

/** A group def with the C++ API's defaults and no shape yet. Thread-safe. */
SURGE_API surge_group_def surge_default_group_def(void);

/** Creates a group, all or nothing; writes its handle to *out (may be NULL). Errors:
 *  INVALID_SHAPE, INVALID_ARGUMENT (also spring or barrier particles packed so densely that
 *  one would pair with more than 32 others: a square lattice at a stride below about a third
 *  of a diameter),
 *  CAPACITY_EXCEEDED, INVALID_HANDLE, INVALID_STATE. */
SURGE_API surge_status surge_group_create(surge_world_id world, const surge_group_def* def, surge_group_id* out);
/** Removes now every particle of the group, and the group. */
SURGE_API surge_status surge_group_destroy(surge_world_id world, surge_group_id group);
/** True while `group` names a live group of `world`. Never fails. */
SURGE_API bool surge_group_is_valid(surge_world_id world, surge_group_id group);

/** A group's summary, computed on request. */
typedef struct surge_group_info {
  uint32_t flags; /**< OR of the particle flags its particles were created with. */
  uint32_t group_flags;
  uint32_t count; /**< Particles in the group now. */
  float strength;
  uintptr_t user_data;
  float mass;                 /**< kg (per metre of depth). */
  float inertia;              /**< About its centre of mass (kg m^2). */
  surge_vec2 center;          /**< Centre of mass (metre). */
  surge_vec2 linear_velocity; /**< Of the centre of mass (m/s). */
  float angular_velocity;     /**< rad/s. */
  surge_vec2 position;        /**< The group's frame: where it was created, moved with a rigid group (metre). */
  float angle;                /**< The frame's angle (radian, in (-pi, pi]). */
} surge_group_info;

/** LiquidFun's JoinParticleGroups: b's particles join a, the flags unite, springs and
 *  elastic triads are made across the two where the particles have those flags; b is gone.
 *  INVALID_ARGUMENT when the two overlap beyond surge_group_create's pair bound. */
SURGE_API surge_status surge_group_join(surge_world_id world, surge_group_id a, surge_group_id b);
/** LiquidFun's SplitParticleGroup: each connected part but the largest becomes a group of
 *  its own (see surge::ParticleSystem::splitGroup). Writes min(made, capacity) new groups to
 *  `out` (may be NULL when capacity is 0) and how many were made to *count; the split
 *  happens whatever the capacity. */
SURGE_API surge_status surge_group_split(surge_world_id world, surge_group_id group, surge_group_id* out,
                                         uint32_t capacity, uint32_t* count);
/** surge_particle_apply_force shared equally among the group's particles that are not walls. */
SURGE_API surge_status surge_group_apply_force(surge_world_id world, surge_group_id group, surge_vec2 force);
/** surge_particle_apply_linear_impulse shared the same way: the group's momentum changes by `impulse`. */
SURGE_API surge_status surge_group_apply_linear_impulse(surge_world_id world, surge_group_id group,
                                                        surge_vec2 impulse);
/** Where the particle sits in its group's frame (surge_group_info's position and angle):
 *  placed by the frame, it is where a renderer draws the particle on a rigid group. Zero for
 *  a particle of no group. */
SURGE_API surge_status surge_particle_get_rest_offset(surge_world_id world, surge_particle_id particle,
                                                      surge_vec2* out);
/** A group's summary (count, mass, centre, inertia, velocities), computed now. */
SURGE_API surge_status surge_group_get_info(surge_world_id world, surge_group_id group, surge_group_info* out);
/** The group's particles in creation order: writes min(count, capacity) handles to `out`
 *  (may be NULL when capacity is 0) and the group's particle count to *count. */
SURGE_API surge_status surge_group_get_particles(surge_world_id world, surge_group_id group, surge_particle_id* out,
                                                 uint32_t capacity, uint32_t* count);

/* ==== Bodies and fixtures ================================================================ */

/** Body types (Box2D's). */
typedef enum surge_body_type {
  SURGE_BODY_STATIC = 0,
  SURGE_BODY_KINEMATIC = 1,
  SURGE_BODY_DYNAMIC = 2
} surge_body_type;

/** A rigid body to create (b2BodyDef). Start from surge_default_body_def(). */
typedef struct surge_body_def {
  surge_body_type type;
  surge_vec2 position;        /**< Body origin (metre), finite. */
  float angle;                /**< radian, finite. */
  surge_vec2 linear_velocity; /**< m/s of the origin, finite. */
  float angular_velocity;     /**< rad/s, finite. */
  float linear_damping;       /**< >= 0. */
  float angular_damping;      /**< >= 0. */
  float gravity_scale;        /**< finite; default 1. */
  bool allow_sleep;
  bool awake;
  bool fixed_rotation;
  bool bullet;
  uintptr_t user_data;    /**< Opaque to Surge. */
  int32_t internal_value; /**< Cookie set by surge_default_body_def(). */
} surge_body_def;

/** A body def with Box2D's defaults (a static body at the origin). Thread-safe. */
SURGE_API surge_body_def surge_default_body_def(void);

/** Creates a body (no fixtures yet); writes its handle to *out (may be NULL). Errors:
 *  INVALID_ARGUMENT, INVALID_HANDLE, INVALID_STATE. */
SURGE_API surge_status surge_body_create(surge_world_id world, const surge_body_def* def, surge_body_id* out);
/** Destroys a body and its fixtures (their handles go stale). A scene body's scripted motion
 *  goes with it. */
SURGE_API surge_status surge_body_destroy(surge_world_id world, surge_body_id body);
/** True while `body` names a live body of `world`. Never fails. */
SURGE_API bool surge_body_is_valid(surge_world_id world, surge_body_id body);

/** The world's bodies in creation order (for a scene: file order). Writes min(count,
 *  capacity) handles to `out` (may be NULL when capacity is 0) and the body count to *count. */
SURGE_API surge_status surge_world_get_bodies(surge_world_id world, surge_body_id* out, uint32_t capacity,
                                              uint32_t* count);

/** The body's type. */
SURGE_API surge_status surge_body_get_type(surge_world_id world, surge_body_id body, surge_body_type* out);
/** The body origin's position (metre) and angle (radian). */
SURGE_API surge_status surge_body_get_transform(surge_world_id world, surge_body_id body, surge_transform* out);
/** Teleports the body (finite values); the particles take it where it is now. */
SURGE_API surge_status surge_body_set_transform(surge_world_id world, surge_body_id body, surge_transform transform);
/** Velocity of the centre of mass (m/s). */
SURGE_API surge_status surge_body_get_linear_velocity(surge_world_id world, surge_body_id body, surge_vec2* out);
/** Ignored by static bodies (Box2D's rule). Finite. */
SURGE_API surge_status surge_body_set_linear_velocity(surge_world_id world, surge_body_id body, surge_vec2 velocity);
/** Angular velocity (rad/s). */
SURGE_API surge_status surge_body_get_angular_velocity(surge_world_id world, surge_body_id body, float* out);
/** Sets the angular velocity (rad/s, finite); ignored by static bodies. */
SURGE_API surge_status surge_body_set_angular_velocity(surge_world_id world, surge_body_id body, float velocity);
/** Centre of mass in world coordinates (metre). */
SURGE_API surge_status surge_body_get_world_center(surge_world_id world, surge_body_id body, surge_vec2* out);
/** Mass (kg) of a dynamic body; 0 for static and kinematic ones. */
SURGE_API surge_status surge_body_get_mass(surge_world_id world, surge_body_id body, float* out);
/** Rotational inertia about the centre of mass (kg m^2). */
SURGE_API surge_status surge_body_get_inertia(surge_world_id world, surge_body_id body, float* out);
/** The user data the body was created with (0 for a scene file's bodies). */
SURGE_API surge_status surge_body_get_user_data(surge_world_id world, surge_body_id body, uintptr_t* out);
/** Whether Box2D has the body awake. */
SURGE_API surge_status surge_body_is_awake(surge_world_id world, surge_body_id body, bool* out);
/** Wakes the body or puts it to sleep. */
SURGE_API surge_status surge_body_set_awake(surge_world_id world, surge_body_id body, bool awake);

/* Forces (N) and impulses (N s) at world points (metre); torques in N m. All finite. Only
 * dynamic bodies respond (Box2D's rule); `wake` wakes a sleeping body first. */
SURGE_API surge_status surge_body_apply_force(surge_world_id world, surge_body_id body, surge_vec2 force,
                                              surge_vec2 point, bool wake);
/** A force at the centre of mass (no torque). */
SURGE_API surge_status surge_body_apply_force_to_center(surge_world_id world, surge_body_id body, surge_vec2 force,
                                                        bool wake);
/** A torque (N m). */
SURGE_API surge_status surge_body_apply_torque(surge_world_id world, surge_body_id body, float torque, bool wake);
/** An impulse (N s) at a world point: changes the velocity now. */
SURGE_API surge_status surge_body_apply_linear_impulse(surge_world_id world, surge_body_id body, surge_vec2 impulse,
                                                       surge_vec2 point, bool wake);
/** An impulse at the centre of mass. */
SURGE_API surge_status surge_body_apply_linear_impulse_to_center(surge_world_id world, surge_body_id body,
                                                                 surge_vec2 impulse, bool wake);
/** An angular impulse (N m s). */
SURGE_API surge_status surge_body_apply_angular_impulse(surge_world_id world, surge_body_id body, float impulse,
                                                        bool wake);

/** The body's fixtures, newest first (Box2D's order). Writes min(count, capacity) handles to
 *  `out` (may be NULL when capacity is 0) and the fixture count to *count. */
SURGE_API surge_status surge_body_get_fixtures(surge_world_id world, surge_body_id body, surge_fixture_id* out,
                                               uint32_t capacity, uint32_t* count);

/** A fixture to attach (b2FixtureDef without the shape). Start from surge_default_fixture_def(). */
typedef struct surge_fixture_def {
  float density;               /**< kg/m^2, finite, >= 0; default 0. Edges and chains have no mass. */
  float friction;              /**< finite, >= 0; default 0.2. */
  float restitution;           /**< finite, >= 0; default 0. */
  float restitution_threshold; /**< m/s, finite, >= 0; default 1. */
  bool is_sensor;              /**< Sensors detect bodies only; particles pass through them. */
  surge_filter filter;         /**< Against other fixtures and against surge_world_def.particle_filter. */
  uintptr_t user_data;         /**< Opaque to Surge. */
  int32_t internal_value;      /**< Cookie set by surge_default_fixture_def(). */
} surge_fixture_def;

/** A fixture def with Box2D's defaults. Thread-safe. */
SURGE_API surge_fixture_def surge_default_fixture_def(void);

/** Attaches a fixture of `shape` (body-local coordinates) to `body`; writes its handle to *out
 *  (may be NULL). Shapes Box2D would assert on are refused first: polygons with more than 8
 *  vertices, vertices or box sides closer than 0.005 m, zero or near-zero area, non-convex
 *  outlines, zero-length edges, a polygon too far from the body origin for its size, a
 *  dynamic body whose rotational inertia would round away. Errors: INVALID_SHAPE, INVALID_ARGUMENT, INVALID_HANDLE,
 *  INVALID_STATE. */
SURGE_API surge_status surge_fixture_create(surge_world_id world, surge_body_id body, const surge_fixture_def* def,
                                            const surge_shape* shape, surge_fixture_id* out);
/** Detaches and destroys a fixture. */
SURGE_API surge_status surge_fixture_destroy(surge_world_id world, surge_fixture_id fixture);
/** True while `fixture` names a live fixture of `world`. Never fails. */
SURGE_API bool surge_fixture_is_valid(surge_world_id world, surge_fixture_id fixture);
/** The body a fixture is attached to. */
SURGE_API surge_status surge_fixture_get_body(surge_world_id world, surge_fixture_id fixture, surge_body_id* out);
/** The Box2D shape type: a box is a SURGE_SHAPE_POLYGON. */
SURGE_API surge_status surge_fixture_get_shape_type(surge_world_id world, surge_fixture_id fixture,
                                                    surge_shape_type* out);
/** The user data the fixture was created with (0 for a scene file's fixtures). */
SURGE_API surge_status surge_fixture_get_user_data(surge_world_id world, surge_fixture_id fixture, uintptr_t* out);
/** The fixture's collision filter. */
SURGE_API surge_status surge_fixture_get_filter(surge_world_id world, surge_fixture_id fixture, surge_filter* out);
/** Changes the filter from the next step (bodies and particles). */
SURGE_API surge_status surge_fixture_set_filter(surge_world_id world, surge_fixture_id fixture, surge_filter filter);

/* ==== Contact events ===================================================================== */

/** A particle with SURGE_PARTICLE_FIXTURE_CONTACT_LISTENER beginning or ending a contact
 *  (closer than a diameter in the last substep) with one child of a fixture (a chain has one
 *  child per segment). */
typedef struct surge_contact_event {
  surge_particle_id particle; /**< Stale in an end event if the particle was destroyed. */
  surge_body_id body;
  surge_fixture_id fixture;
  int32_t child_index;
} surge_contact_event;

/** The contact events of the last step: begins, then ends, each in (particle slot, body,
 *  fixture child) order. Pairs whose fixture left the world get no end event. */
typedef struct surge_contact_events {
  const surge_contact_event* begin_events;
  uint32_t begin_count;
  const surge_contact_event* end_events;
  uint32_t end_count;
} surge_contact_events;

/** The events of the last step. The arrays are held by the world and stay valid until its
 *  next step or its destruction; NULL when the count is 0. */
SURGE_API surge_status surge_world_get_contact_events(surge_world_id world, surge_contact_events* out);

/** A particle with SURGE_PARTICLE_DESTRUCTION_LISTENER that was destroyed. */
typedef struct surge_destruction_event {
  surge_particle_id particle; /**< Stale by now: for matching what the program kept. */
  uintptr_t user_data;
  surge_vec2 position; /**< Where it was when removed (metre). */
} surge_destruction_event;

/** The particles with SURGE_PARTICLE_DESTRUCTION_LISTENER destroyed since the last call,
 *  however they went (destroyed, by age, in a shape, with their group), each once, in the
 *  order they were removed. *events points at *count events held by the world until the
 *  next call or its destruction (NULL when *count is 0). */
SURGE_API surge_status surge_world_take_destruction_events(surge_world_id world, const surge_destruction_event** events,
                                                           uint32_t* count);

/** Two particles, one of them at least with SURGE_PARTICLE_PARTICLE_CONTACT_LISTENER, that
 *  began or ended touching; `a` has the smaller slot. */
typedef struct surge_particle_contact_event {
  surge_particle_id a, b;
} surge_particle_contact_event;

typedef struct surge_particle_contact_events {
  const surge_particle_contact_event* begin_events;
  uint32_t begin_count;
  const surge_particle_contact_event* end_events;
  uint32_t end_count;
} surge_particle_contact_events;

/** The particle-particle events of the last step, each list ordered by (a, b) (the same for
 *  any thread count). Arrays held by the world until its next step or destruction. */
SURGE_API surge_status surge_world_get_particle_contact_events(surge_world_id world,
                                                               surge_particle_contact_events* out);

/** Should two touching particles (one at least with SURGE_PARTICLE_PARTICLE_CONTACT_FILTER)
 *  be a contact? Called during the step on one thread, in contact order, once per pair and
 *  substep; it must not call the API. */
typedef bool surge_particle_filter_fn(void* context, surge_particle_id a, surge_particle_id b);
/** Sets (or, with NULL, clears) the particle contact filter. */
SURGE_API surge_status surge_world_set_particle_contact_filter(surge_world_id world, surge_particle_filter_fn* fn,
                                                               void* context);

/** LiquidFun's stuck-particle count: particles touching two or more fixtures in more than
 *  `substeps` consecutive substeps (0 turns it off; negative is INVALID_ARGUMENT). */
SURGE_API surge_status surge_world_set_stuck_threshold(surge_world_id world, int32_t substeps);
/** The last substep's stuck candidates, by slot: *particles points at *count handles held by
 *  the world until its next step (NULL when *count is 0). */
SURGE_API surge_status surge_world_get_stuck_candidates(surge_world_id world, const surge_particle_id** particles,
                                                        uint32_t* count);

/* ==== Queries ============================================================================ */
/* During a query callback the world may be read (getters, arrays, nested queries) but not
 * changed: every changing call, step and destroy returns SURGE_ERROR_INVALID_STATE. The
 * callbacks run on the calling thread. */

/** Return false to stop the query. */
typedef bool surge_particle_query_fn(void* context, surge_particle_id particle, uint32_t index);
/** Calls `fn` for every particle whose centre lies in `aabb` (boundary included), in array
 *  index order, through the particle grid. Errors: INVALID_ARGUMENT (NULL fn, non-finite or
 *  inverted box). */
SURGE_API surge_status surge_world_query_particles(surge_world_id world, surge_aabb aabb, surge_particle_query_fn* fn,
                                                   void* context);

/** Calls `fn` for every particle whose centre lies in `shape` placed by `transform` (with
 *  the shape test's small tolerance), in index order, through the particle grid. Errors:
 *  INVALID_SHAPE, INVALID_ARGUMENT (NULL fn, non-finite transform). */
SURGE_API surge_status surge_world_query_particles_in_shape(surge_world_id world, const surge_shape* shape,
                                                            surge_transform transform, surge_particle_query_fn* fn,
                                                            void* context);

/** A particle the ray reaches: the segment comes within a diameter of its centre at `point`
 *  (fraction of the segment), `normal` from the centre to the point. Return false to stop. */
typedef bool surge_particle_ray_fn(void* context, surge_particle_id particle, uint32_t index, surge_vec2 point,
                                   surge_vec2 normal, float fraction);
/** Calls `fn` for every particle the segment p1-p2 reaches (LiquidFun's rule: one whose
 *  reach holds p1 is not hit), by fraction then index, so the first call is the closest.
 *  Errors: INVALID_ARGUMENT (NULL fn, non-finite points). */
SURGE_API surge_status surge_world_ray_cast_particles(surge_world_id world, surge_vec2 p1, surge_vec2 p2,
                                                      surge_particle_ray_fn* fn, void* context);

/** The box of every particle centre grown by a diameter (LiquidFun's ComputeAABB); with no
 *  particles lower is +inf and upper -inf. */
SURGE_API surge_status surge_world_compute_particle_aabb(surge_world_id world, surge_aabb* out);
/** LiquidFun's ComputeCollisionEnergy over the last substep's contacts (J per metre of depth). */
SURGE_API surge_status surge_world_get_collision_energy(surge_world_id world, double* out);

/** Return false to stop the query. */
typedef bool surge_fixture_query_fn(void* context, surge_fixture_id fixture);
/** Calls `fn` for every fixture whose Box2D bounding box overlaps `aabb` (Box2D's order). */
SURGE_API surge_status surge_world_query_fixtures(surge_world_id world, surge_aabb aabb, surge_fixture_query_fn* fn,
                                                  void* context);

/** Box2D's ray-cast protocol: return -1 to ignore this fixture, 0 to stop, `fraction` to clip
 *  the ray to this hit, 1 to go on unclipped. `point` and `normal` are in world coordinates;
 *  `fraction` is along p1 -> p2. */
typedef float surge_ray_cast_fn(void* context, surge_fixture_id fixture, surge_vec2 point, surge_vec2 normal,
                                float fraction);
/** Casts the segment p1 -> p2 against the fixtures (p1 != p2, finite). */
SURGE_API surge_status surge_world_ray_cast(surge_world_id world, surge_vec2 p1, surge_vec2 p2, surge_ray_cast_fn* fn,
                                            void* context);

/* ==== Scene files ======================================================================== */

/** How to load a scene file ("surge-scene-1", docs/scene-format.md, the format `surge run`
 *  reads). Start from surge_default_scene_def(). */
typedef struct surge_scene_def {
  int32_t thread_count;              /**< > 0 replaces the file's world.threads; 0 keeps it. */
  const char* const* override_names; /**< override_count names of declared "parameters". */
  const double* override_values;     /**< Their values. */
  uint32_t override_count;
  surge_fixture_filter_fn* fixture_filter; /**< As surge_world_def.fixture_filter. */
  void* fixture_filter_context;
  int32_t internal_value; /**< Cookie set by surge_default_scene_def(). */
} surge_scene_def;

/** A scene def that keeps the file's thread count and has no overrides. Thread-safe. */
SURGE_API surge_scene_def surge_default_scene_def(void);

/** Loads the scene file at `path` (UTF-8) into a new world: its particle system, groups,
 *  particles, bodies, emitters and scripted motions. Use surge_scene_load. A refused file is
 *  INVALID_ARGUMENT with the loader's message ("FILE: JSON.PATH: problem"); a mismatched
 *  header is INVALID_STATE. Thread-safe. */
SURGE_API surge_status surge_scene_load_with_version(const char* path, const surge_scene_def* def,
                                                     int32_t header_version, surge_world_id* out);
static inline surge_status surge_scene_load(const char* path, const surge_scene_def* def, surge_world_id* out) {
  return surge_scene_load_with_version(path, def, SURGE_VERSION, out);
}
/** The same from `length` bytes of JSON text; `source_name` names it in messages. */
SURGE_API surge_status surge_scene_parse_with_version(const char* text, size_t length, const char* source_name,
                                                      const surge_scene_def* def, int32_t header_version,
                                                      surge_world_id* out);
static inline surge_status surge_scene_parse(const char* text, size_t length, const char* source_name,
                                             const surge_scene_def* def, surge_world_id* out) {
  return surge_scene_parse_with_version(text, length, source_name, def, SURGE_VERSION, out);
}

/** What a scene file set. Strings are owned by the world and valid until it is destroyed. */
typedef struct surge_scene_info {
  const char* name;
  const char* description; /**< "" if the file has none. */
  float time_step;         /**< The file's dt (second). */
  double duration;         /**< Default run length (second). */
  bool has_bounds;
  surge_aabb bounds; /**< Only meaningful with has_bounds. */
  uint32_t emitter_count;
  uint32_t motion_count; /**< Scripted kinematic bodies. */
} surge_scene_info;

/** Errors: INVALID_STATE for a world that was not loaded from a scene file. */
SURGE_API surge_status surge_world_get_scene_info(surge_world_id world, surge_scene_info* out);

/** One scene step of the file's dt, as `surge run` does: scripted motions set their bodies'
 *  velocities, emitters create their particles, then surge_world_step. Errors: as
 *  surge_world_step, INVALID_STATE for a world not loaded from a scene file, INVALID_ARGUMENT
 *  for a motion expression that is not finite now (nothing changed). */
SURGE_API surge_status surge_world_step_scene(surge_world_id world);

#ifdef __cplusplus
}
#endif

#endif /* SURGE_SURGE_H */
