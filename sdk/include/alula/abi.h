/*
 * Alula plugin boundary, ABI version 1.1 (1.0 plus the hooks appended at the end of the
 * function table; see "ABI 1.1" there).
 *
 * This is the only thing the kernel and a plugin share at run time. It is plain C:
 * raw arrays, opaque handles, function pointers and status codes. Nothing of std::,
 * Eigen or C++ exceptions crosses it. The header-only C++ SDK (alula/sdk.hpp) builds
 * everything below from ordinary C++ classes; plugin authors rarely read this file.
 *
 * Versioning
 *   ALULA_ABI_MAJOR changes only when an existing struct or function changes meaning
 *   or layout; the loader refuses a plugin of another major. ALULA_ABI_MINOR grows when
 *   something is appended (a new kind, a new optional hook at the end of the vtable, a
 *   new host service at the end of alula_host); the loader knows the struct sizes of
 *   every minor it supports and refuses a plugin whose sizes differ from those of the
 *   minor it declares, or whose minor is newer than the kernel's.
 *
 * Conventions (docs/sdk.md says the same in more words)
 *   - Every vector is expressed in the global (inertial) frame unless its name says
 *     otherwise.
 *   - Node n is a rigid frame: position x (global), orientation R (3x3, column-major;
 *     its columns are the node axes in global components, so v_global = R v_node),
 *     velocity v = dx/dt (global), angular velocity w (global, spatial):
 *     dR/dt R^T = [w x]. The "rate" of a node is the time derivative of its velocity
 *     pair: a = dv/dt and w_dot = dw/dt (time derivative of the global components).
 *   - Virtual rotations are spatial: delta R R^T = [theta_delta x]. Jacobian columns of a
 *     node's orientation are with respect to theta_delta, never with respect to any
 *     parametrisation (the kernel's is private and chained by the kernel).
 *   - A residual entry of a node is the generalised force the node must supply to the
 *     instance for equilibrium: sum over instances of r = 0. Inertia writes m a,
 *     a spring writes its internal force, an applied load F writes -F. Moments are
 *     work-conjugate to theta_delta (global components, about the node position).
 *   - Local numbering of an instance with nn nodes and ni internal unknowns:
 *       rows:    6 n + c, c = 0..2 force, 3..5 moment;      then 6 nn + k, k < ni
 *       columns: 12 n + c, c = 0..2 position x, 3..5 rotation theta_delta,
 *                6..8 velocity v, 9..11 angular velocity w;  then 12 nn + k, k < ni
 *     The Jacobian call adds alpha dF/dy + beta dF/dy' in one pass: a position column
 *     holds alpha dF/dx (residuals never depend on dx/dt: they use v); a velocity column
 *     holds alpha dF/dv + beta dF/da; an internal column alpha dF/dq + beta dF/dq'.
 *     IDA uses alpha = 1, beta = cj; statics alpha = 1, beta = 0; eigen each alone.
 *   - A constraint with m equations has m internal unknowns, its multipliers; its rows
 *     6 nn + k hold g_k (or a time derivative of it, see alula_eval.level) and its node
 *     rows hold the reactions G^T lambda at every level. Level 2 is needed only for g
 *     itself, which depends on x, R and t (the kernel knows no jerk).
 *   - Jacobian entries that are exactly zero may be written anywhere in the local
 *     range, also outside a declared sparsity pattern; non-zero ones must lie inside it.
 *   - Threads: the kernel never calls two hooks of one instance at the same time; hooks
 *     of different instances may run concurrently.
 *   - q and q_dot may be NULL when the instance has no internal unknowns.
 */
#ifndef ALULA_ABI_H
#define ALULA_ABI_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define ALULA_ABI_MAJOR 1
#define ALULA_ABI_MINOR 2

/* The name of the one symbol every plugin exports. */
#define ALULA_ENTRY_POINT_NAME "alula_plugin_manifest"

typedef double alula_real;   /* every floating-point number crossing the boundary */
typedef int64_t alula_index; /* every count and index crossing the boundary */

/* ---------------------------------------------------------------- status codes */

typedef enum alula_status {
  ALULA_OK = 0,
  ALULA_RECOVERABLE = 1, /* the solver may retry (smaller step, cut-back) */
  ALULA_FATAL = 2        /* the run stops with the plugin's message */
} alula_status;

/* Written by a plugin when it returns something other than ALULA_OK. */
#define ALULA_MESSAGE_CAPACITY 1024
typedef struct alula_message {
  char text[ALULA_MESSAGE_CAPACITY]; /* NUL-terminated, truncated if longer */
} alula_message;

/* ------------------------------------------------------------------ kinds, flags */

typedef enum alula_kind {
  ALULA_KIND_CONTRIBUTION = 1, /* forces/equations on nodes, optional internal unknowns */
  ALULA_KIND_CONSTRAINT = 2,   /* holonomic equations with Lagrange multipliers */
  ALULA_KIND_AERO_MODEL = 3,   /* owns lifting surfaces and wake; loads at its points */
  ALULA_KIND_MAPPER = 4        /* linear interface operator H between point clouds */
} alula_kind;

/* Type flags (alula_type_decl.flags), also allowed per instance (alula_instance_info). */
#define ALULA_FLAG_APPROXIMATE_JACOBIAN 0x1u /* skip only the exactness check */
#define ALULA_FLAG_RIGID_INVARIANT                                               \
  0x2u                            /* unstressed state moved rigidly: zero forces \
                                   */
#define ALULA_FLAG_OBJECTIVE 0x4u /* forces rotate with a superposed rigid rotation */
#define ALULA_FLAG_BALANCED 0x8u  /* internal forces and moments sum to zero */
#define ALULA_FLAG_CONTINUUM                                                   \
  0x10u /* an element of a continuum: the relative rotations of its nodes stay \
           below a half turn, so conformance states rotate its nodes together */
#define ALULA_FLAG_CONCURRENT                                                  \
  0x20u /* type flag: hooks of DISTINCT instances may run at the same time (no \
           shared mutable state); one instance is never entered twice at once */

/* ------------------------------------------------------------------- parameters */

typedef enum alula_param_type {
  ALULA_PARAM_REAL = 1,       /* JSON number */
  ALULA_PARAM_INTEGER = 2,    /* JSON integer */
  ALULA_PARAM_BOOL = 3,       /* JSON true/false */
  ALULA_PARAM_STRING = 4,     /* JSON string */
  ALULA_PARAM_ENUM = 5,       /* JSON string, one of alula_param_decl.choices */
  ALULA_PARAM_REAL_ARRAY = 6, /* JSON array of numbers; length = decl.length if > 0 */
  ALULA_PARAM_NODE = 7,       /* a node label -> kernel node id */
  ALULA_PARAM_NODE_LIST = 8,  /* array of node labels, or a node-set name -> node ids */
  ALULA_PARAM_DRIVE = 9, /* number, drive name or expression of t, lambda -> drive id */
  ALULA_PARAM_INSTANCE = 10, /* label of another instance (resolved later by find) */
  ALULA_PARAM_JSON = 11      /* any JSON value, passed as its serialised text */
} alula_param_type;

typedef struct alula_param_decl {
  const char* name;         /* [a-z][a-z0-9_]*, unique in the type */
  int32_t type;             /* alula_param_type */
  int32_t required;         /* 1: must be given (default_json ignored) */
  const char* unit;         /* SI-consistent unit text, "" if dimensionless, "-" n/a */
  const char* doc;          /* one line */
  const char* default_json; /* JSON text of the default; NULL if none */
  alula_real min;           /* inclusive bounds for REAL, INTEGER, REAL_ARRAY items; */
  alula_real max;           /* -HUGE_VAL / HUGE_VAL when unbounded */
  int32_t min_exclusive;    /* 1: value must be > min */
  int32_t max_exclusive;    /* 1: value must be < max */
  alula_index length;       /* REAL_ARRAY / NODE_LIST: required length, 0 = any */
  const char* choices;      /* ENUM: choices separated by '|' */
} alula_param_decl;

/* A validated parameter as the kernel hands it to create, one per declaration and in
 * declaration order. Pointers stay valid only during the create call. */
typedef struct alula_param_value {
  const char* name;
  int32_t type;
  int32_t given;           /* 1 if written in the config, 0 if the default was used */
  alula_real real;         /* REAL; INTEGER and BOOL also here as 0/1 */
  int64_t integer;         /* INTEGER, BOOL, ENUM choice index, NODE id, DRIVE id */
  const char* text;        /* STRING, ENUM choice, INSTANCE label, JSON text,
                              NODE label, DRIVE source text */
  alula_index count;       /* elements in reals or ids */
  const alula_real* reals; /* REAL_ARRAY */
  const alula_index* ids;  /* NODE_LIST node ids */
} alula_param_value;

/* -------------------------------------------------------------- node kinematics */

typedef struct alula_node_state {
  alula_real x[3];     /* position, global */
  alula_real R[9];     /* orientation, column-major, node axes in global components */
  alula_real v[3];     /* velocity dx/dt, global */
  alula_real w[3];     /* angular velocity, global: dR/dt R^T = [w x] */
  alula_real a[3];     /* dv/dt */
  alula_real w_dot[3]; /* dw/dt */
} alula_node_state;

typedef enum alula_analysis {
  ALULA_ANALYSIS_STATIC = 1,
  ALULA_ANALYSIS_DYNAMIC = 2,
  ALULA_ANALYSIS_EIGEN = 3,
  ALULA_ANALYSIS_CHECK = 4 /* conformance harness, model checks */
} alula_analysis;

/* Everything an evaluation depends on. Pointers valid during the call only. */
typedef struct alula_eval {
  alula_real t;                  /* time */
  alula_real lambda;             /* static load parameter, 0..1; 1 in dynamics */
  int32_t analysis;              /* alula_analysis */
  int32_t level;                 /* constraints: 0 rows hold g, 1 dg/dt, 2 d2g/dt2
                                    (total derivatives along the node motion and
                                    the drives); contributions: always 0 */
  alula_index n_nodes;           /* = alula_instance_info.n_nodes */
  const alula_node_state* nodes; /* in the order of alula_instance_info.nodes */
  alula_index n_internal;        /* = alula_instance_info.n_internal */
  const alula_real* q;           /* internal unknowns (multipliers for a constraint) */
  const alula_real* q_dot;       /* their time derivatives (zero in statics) */
} alula_eval;

/* ------------------------------------------------------------ Jacobian writer */

/* Adds entries of alpha dF/dy + beta dF/dy' in the instance's local numbering. The
 * kernel maps them through a scatter map computed once; entries outside the declared
 * pattern are an error (the call returns ALULA_FATAL from the writer's view: the
 * kernel reports the instance, row and column). Entries at the same place add up. */
typedef struct alula_jacobian_writer {
  void* ctx;
  void (*add)(void* ctx, alula_index row, alula_index col, alula_real value);
  /* A dense block, column-major with leading dimension ld >= n_rows. */
  void (*add_block)(void* ctx, alula_index row0, alula_index col0, alula_index n_rows,
                    alula_index n_cols, const alula_real* values, alula_index ld);
} alula_jacobian_writer;

/* --------------------------------------------------------------- output fields */

typedef enum alula_output_location {
  ALULA_OUTPUT_INSTANCE = 1, /* one value set per instance (a VTU cell) */
  ALULA_OUTPUT_NODE = 2      /* one value set per node of the instance */
} alula_output_location;

typedef struct alula_output_decl {
  const char* name;     /* e.g. "membrane_force" */
  const char* unit;     /* e.g. "N/m" */
  int32_t location;     /* alula_output_location */
  int32_t n_components; /* e.g. 3 for a vector, 9 for a tensor */
} alula_output_decl;

/* VTK cell type the kernel draws an instance as (VTU output); 0 = not drawn. */
#define ALULA_CELL_NONE 0
#define ALULA_CELL_VERTEX 1
#define ALULA_CELL_LINE 3
#define ALULA_CELL_QUAD 9
#define ALULA_CELL_QUADRATIC_EDGE 21

/* --------------------------------------------------------------- instance info */

/* Filled by create. Pointers are owned by the instance and stay valid until destroy. */
typedef struct alula_instance_info {
  alula_index n_nodes;
  const alula_index* nodes;      /* kernel node ids the instance touches */
  alula_index n_internal;        /* contribution: own unknowns; constraint: equations */
  const int32_t* internal_class; /* per internal unknown, alula_internal_class; NULL =
                                    all ALULA_INTERNAL_ALGEBRAIC (contribution) or
                                    ALULA_INTERNAL_MULTIPLIER (constraint) */
  const alula_real* internal_scale; /* typical magnitude of each internal unknown (the
                                       kernel scales its absolute tolerance); NULL = 1 */
  uint32_t flags;                   /* OR-ed with the type's flags */
  int32_t cell_type;                /* ALULA_CELL_*, node order = nodes */
  alula_index n_outputs;
  const alula_output_decl* outputs;
  /* Cell fields of the geometry the instance draws itself (visual_mesh hook). */
  alula_index n_visual_fields;
  const alula_output_decl* visual_fields;
  /* Sparsity: n_pattern < 0 means dense over all local rows and columns; otherwise
   * the local (row, col) pairs the Jacobian may touch. */
  alula_index n_pattern;
  const alula_index* pattern_rows;
  const alula_index* pattern_cols;
} alula_instance_info;

typedef enum alula_internal_class {
  ALULA_INTERNAL_DIFFERENTIAL = 1, /* its rate appears: in the IDA error test */
  ALULA_INTERNAL_ALGEBRAIC = 2,    /* no rate: excluded from the error test */
  ALULA_INTERNAL_MULTIPLIER = 3    /* a Lagrange multiplier */
} alula_internal_class;

/* ------------------------------------------------------------- host services */

struct alula_type_vtable;

/* Another instance, found by label: its plugin-side handle, function table and
 * info. A coupling contribution calls an aero model and a mapper this way. */
typedef struct alula_instance_ref {
  void* self;
  const struct alula_type_vtable* vtable;
  const alula_instance_info* info;
  int32_t kind;
  const char* type_name;
} alula_instance_ref;

typedef enum alula_log_level {
  ALULA_LOG_TRACE = 0,
  ALULA_LOG_DEBUG = 1,
  ALULA_LOG_INFO = 2,
  ALULA_LOG_WARN = 3,
  ALULA_LOG_ERROR = 4
} alula_log_level;

/* Handed to create; valid for the instance's lifetime. Calls from any hook. */
typedef struct alula_host {
  void* ctx;
  /* Logging through the kernel's logger, prefixed with the instance label. */
  void (*log)(void* ctx, int32_t level, const char* message);
  /* Current kinematics of any node (not only the instance's own). */
  alula_status (*node_state)(void* ctx, alula_index node, alula_node_state* out);
  /* Reference (initial, undeformed) position and orientation of a node. */
  alula_status (*node_reference)(void* ctx, alula_index node, alula_real x0[3],
                                 alula_real R0[9]);
  /* Current time and static load parameter of the analysis. */
  alula_real (*time)(void* ctx);
  alula_real (*load_parameter)(void* ctx);
  /* A drive (ALULA_PARAM_DRIVE id) at (t, lambda): out = value, d/dt, d2/dt2. */
  alula_status (*drive)(void* ctx, alula_index drive, alula_real t, alula_real lambda,
                        alula_real out[3]);
  /* Another instance by its config label; ALULA_FATAL if none or of another kind
   * (kind 0 accepts any). Valid only after every instance is created: call it from
   * a hook, not from create. */
  alula_status (*find_instance)(void* ctx, const char* label, int32_t kind,
                                alula_instance_ref* out);
  /* Label of this instance (for messages). */
  const char* (*instance_label)(void* ctx);
  /* A user expression (muparser syntax, with the config's constants) of the named
   * variables, e.g. "k*theta + c*theta_dot^3" of {"theta", "theta_dot"}: compile once
   * (create may call it), then evaluate its value and, if gradient is not NULL, its
   * n_vars partial derivatives (accurate differencing: ~1e-10 relative). */
  alula_status (*expression_compile)(void* ctx, const char* text, alula_index n_vars,
                                     const char* const* var_names, alula_index* id,
                                     alula_message* msg);
  alula_status (*expression_eval)(void* ctx, alula_index id, const alula_real* vars,
                                  alula_real* value, alula_real* gradient);
} alula_host;

/* ------------------------------------------------------------ function table */

/* Every hook is optional unless the kind's row below says required; NULL means not
 * implemented. All hooks return a status and, when it is not ALULA_OK, fill msg.
 *
 *   kind          required hooks
 *   contribution  create, destroy, residual, jacobian
 *   constraint    create, destroy, residual, jacobian (levels 0, 1; residual 0, 1, 2)
 *   aero model    create, destroy, aero_n_points, aero_reference_points, aero_loads
 *   mapper        create, destroy, mapper_build, mapper_apply, mapper_apply_transpose
 *
 * Side effects: residual, jacobian, output, energy, mass, aero_loads, aero_loads_rates,
 * aero_jacobian, next_event and the mapper applications must not change the instance;
 * commit, event, aero_advance, load_state and mapper_build are the only hooks that
 * may. */
typedef struct alula_type_vtable {
  /* lifecycle */
  alula_status (*create)(const alula_host* host, const alula_param_value* params,
                         alula_index n_params, void** self, alula_instance_info* info,
                         alula_message* msg);
  void (*destroy)(void* self);

  /* equations: f has 6 nn + ni entries, zeroed by the kernel; add into it */
  alula_status (*residual)(void* self, const alula_eval* ev, alula_real* f,
                           alula_message* msg);
  alula_status (*jacobian)(void* self, const alula_eval* ev, alula_real alpha,
                           alula_real beta, const alula_jacobian_writer* jw,
                           alula_message* msg);

  /* after an accepted step (or converged load step): the only place state advances */
  alula_status (*commit)(void* self, const alula_eval* ev, alula_message* msg);

  /* checkpoints: internal state as bytes; load(save()) restores it exactly */
  alula_status (*state_size)(void* self, alula_index* n_bytes, alula_message* msg);
  alula_status (*save_state)(void* self, void* buffer, alula_index n_bytes,
                             alula_message* msg);
  alula_status (*load_state)(void* self, const void* buffer, alula_index n_bytes,
                             alula_message* msg);

  /* declared output fields, concatenated in declaration order; node fields repeat
   * per node */
  alula_status (*output)(void* self, const alula_eval* ev, alula_real* values,
                         alula_message* msg);

  /* energies (J): kinetic, and potential (strain + conservative loads) */
  alula_status (*energy)(void* self, const alula_eval* ev, alula_real* kinetic,
                         alula_real* potential, alula_message* msg);
  /* rigid-body mass properties at the current state: mass, first moment m x_c about
   * the global origin, inertia tensor about the global origin (column-major) */
  alula_status (*mass)(void* self, const alula_eval* ev, alula_real* mass,
                       alula_real first_moment[3], alula_real inertia[9],
                       alula_message* msg);

  /* aerodynamic model: points where it takes kinematics and gives loads */
  alula_status (*aero_n_points)(void* self, alula_index* n_points, alula_message* msg);
  alula_status (*aero_reference_points)(void* self, alula_real* xyz, alula_message* msg);
  /* loads f (3 per point, global) for point positions x and velocities v */
  alula_status (*aero_loads)(void* self, alula_real t, const alula_real* x,
                             const alula_real* v, alula_real* f, alula_message* msg);
  /* advance the wake to time t with the points at x, v (accepted step) */
  alula_status (*aero_advance)(void* self, alula_real t, const alula_real* x,
                               const alula_real* v, alula_message* msg);

  /* interface mapper: x_a = H x_s, f_s = H^T f_a, H of size n_a x n_s (scalar weights,
   * the same for each coordinate) */
  alula_status (*mapper_build)(void* self, alula_index n_s, const alula_real* x_s,
                               alula_index n_a, const alula_real* x_a,
                               alula_message* msg);
  alula_status (*mapper_apply)(void* self, const alula_real* x_s, alula_real* x_a,
                               alula_message* msg);
  alula_status (*mapper_apply_transpose)(void* self, const alula_real* f_a,
                                         alula_real* f_s, alula_message* msg);
  /* H as triplets (row = aero point, col = support point) through jw */
  alula_status (*mapper_weights)(void* self, const alula_jacobian_writer* jw,
                                 alula_message* msg);

  /* geometry an instance draws itself (an aerodynamic lattice and its wake): sizes,
   * then points (3 each, global), cells as VTK types with offsets (end of each cell in
   * connectivity) and connectivity (point indices), and one value set per cell for each
   * declared visual field (concatenated in declaration order). ev may be NULL. */
  alula_status (*visual_size)(void* self, const alula_eval* ev, alula_index* n_points,
                              alula_index* n_cells, alula_index* n_connectivity,
                              alula_message* msg);
  alula_status (*visual_mesh)(void* self, const alula_eval* ev, alula_real* points,
                              alula_index* offsets, alula_index* connectivity,
                              int32_t* cell_types, alula_real* cell_values,
                              alula_message* msg);

  /* ---------------------------------------------------------------- ABI 1.1
   * Appended; a plugin of minor 0 has none of them (the kernel reads them as NULL). */

  /* aerodynamic model: loads f (3 per point, global) for point positions x, velocities
   * v and accelerations a (3 per point each), which the unsteady (added-mass) term
   * rho A n dGamma/dt needs. aero_loads is the same evaluation with a = 0. Must not
   * change what any later evaluation returns (an output-only record of the last
   * evaluation is allowed, see aero model outputs in docs/abi.md). */
  alula_status (*aero_loads_rates)(void* self, alula_real t, const alula_real* x,
                                   const alula_real* v, const alula_real* a,
                                   alula_real* f, alula_message* msg);
  /* Jacobian of those loads with the wake frozen (as between two events), added
   * through jw in point numbering: row 3 p + c is component c of the load on point p;
   * column 3 q + c' holds alpha dF/dx_q,c' and column 3 n + 3 q + c' holds
   * alpha dF/dv_q,c' + beta dF/da_q,c' (n points). The instance's
   * ALULA_FLAG_APPROXIMATE_JACOBIAN covers this hook too. */
  alula_status (*aero_jacobian)(void* self, alula_real t, const alula_real* x,
                                const alula_real* v, const alula_real* a,
                                alula_real alpha, alula_real beta,
                                const alula_jacobian_writer* jw, alula_message* msg);

  /* events (any kind): the first time strictly after t at which the instance needs an
   * accepted step to end (its own time grid, e.g. n dt from an integer n, never an
   * accumulated sum), or HUGE_VAL for none. Dynamic analyses only. The kernel merges
   * these with its output times (times closer than 1e-9 of the run's length are one)
   * and ends IDA steps on them. */
  alula_status (*next_event)(void* self, alula_real t, alula_real* t_event,
                             alula_message* msg);
  /* the accepted step just reached a time this instance named by next_event (called
   * after the output rows of that time and after commit), and once at the start of the
   * run with the consistent initial state; may change the instance, like commit. */
  alula_status (*event)(void* self, const alula_eval* ev, alula_message* msg);

  /* ---------------------------------------------------------------- ABI 1.2
   * Appended; a plugin of minor 0 or 1 has none of them (read as NULL). */

  /* mapper: the polynomial degree H reproduces exactly, for every field on the support
   * points (0: constants, the rows sum to one; 1: every affine field, so every finite
   * rigid motion; 2: quadratics). *declared: the degree the instance promises from its
   * parameters (constant over its life). *built: after mapper_build, the lowest degree
   * any row of H reaches (below *declared where a row fell back, e.g. on a singular
   * moment matrix); -1 before the first build. The conformance harness tests H against
   * *declared and asserts *built == *declared on its standard clouds. */
  alula_status (*mapper_order)(void* self, int32_t* declared, int32_t* built,
                               alula_message* msg);
} alula_type_vtable;

/* ------------------------------------------------------------------- manifest */

typedef struct alula_type_decl {
  const char* name; /* unique among all loaded plugins, [a-z][a-z0-9_]* */
  int32_t kind;     /* alula_kind */
  uint32_t flags;   /* ALULA_FLAG_* */
  const char* doc;  /* one paragraph */
  alula_index n_params;
  const alula_param_decl* params;
  const char* example_json; /* a valid parameter object (the conformance harness and
                               `alula describe` use it); node labels in it refer to
                               nodes "n0", "n1", ... */
  const alula_type_vtable* vtable;
} alula_type_decl;

/* Sizes the loader compares, in this order. */
typedef struct alula_struct_sizes {
  uint32_t manifest, type_decl, param_decl, param_value, vtable, host, eval, node_state,
      instance_info, instance_ref, jacobian_writer, output_decl, message;
} alula_struct_sizes;

typedef struct alula_manifest {
  uint32_t abi_major;
  uint32_t abi_minor;
  alula_struct_sizes sizes;
  uint32_t sizeof_real;
  uint32_t sizeof_index;
  const char* sdk_version; /* e.g. "0.1.0" */
  const char* toolchain;   /* "key=value;..." compiler, libstdc++ dual ABI, Eigen
                              version and alignment: reported, never refused */
  const char* plugin_name;
  const char* plugin_version;
  alula_index n_types;
  const alula_type_decl* types;
} alula_manifest;

/* Fill the size table for the ABI this header describes. */
#define ALULA_STRUCT_SIZES_INIT                                                       \
  {                                                                                   \
    (uint32_t)sizeof(alula_manifest), (uint32_t)sizeof(alula_type_decl),              \
        (uint32_t)sizeof(alula_param_decl), (uint32_t)sizeof(alula_param_value),      \
        (uint32_t)sizeof(alula_type_vtable), (uint32_t)sizeof(alula_host),            \
        (uint32_t)sizeof(alula_eval), (uint32_t)sizeof(alula_node_state),             \
        (uint32_t)sizeof(alula_instance_info), (uint32_t)sizeof(alula_instance_ref),  \
        (uint32_t)sizeof(alula_jacobian_writer), (uint32_t)sizeof(alula_output_decl), \
        (uint32_t)sizeof(alula_message)                                               \
  }

/* The entry point: returns a manifest that lives as long as the shared object. */
typedef const alula_manifest* (*alula_entry_point)(void);

#ifdef __cplusplus
}
#endif

#endif /* ALULA_ABI_H */
