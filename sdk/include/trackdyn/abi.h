/* trackdyn foundation-law plugin ABI, version 1.2.
 *
 * This plain-C header is the whole binary contract between trackdyn and a plugin. A plugin is a
 * shared library exporting one function, TRACKDYN_ENTRY_SYMBOL, that returns a pointer to a static
 * td_plugin descriptor. trackdyn checks abi_major (must equal), abi_minor (plugin's must be <= the
 * host's), struct_size and law_struct_size before it touches anything else. Minor versions only
 * append optional members to td_law: a 1.0 plugin's law_struct_size ends before harmonic_stiffness,
 * a 1.1 plugin's before extension_count, and the host never reads a member beyond the plugin's
 * struct_size. ABI 1.2 appended: extensions, nestings, from_nested, fit_choices, relations,
 * parameter_use, state_name, set_log, the status TD_ERROR_NOT_CONVERGED and the log levels.
 *
 * Conventions every law follows:
 *   - u   : deflection of the support, m, positive = compression (the rail moves down).
 *   - v   : rate of u, m/s.
 *   - F   : force of the support on the rail, N, positive = compressive (pushes the rail up).
 *   - laws are written per unit length; the host passes each support's length (tributary length on
 *     a track, sample length on a lab bench), so a law scales its unit-length parameters by it.
 *   - complex stiffness uses the e^{+i w t} convention: F = K* u, Im K* >= 0 for a dissipative law.
 *
 * Ownership: the plugin owns every string and table it returns (static storage); trackdyn owns all
 * state arrays and never frees plugin memory except through td_law::destroy. The library stays
 * loaded as long as any object it made is alive.
 *
 * Errors cross as a status code plus a message written into a caller-provided td_message buffer.
 * C++ exceptions never cross this boundary (the C++ SDK layer catches them).
 *
 * Threading rules (what the host does, and so what a plugin may rely on and must allow):
 *   - set_log is called once, right after loading, before any other function of the law;
 *   - create, destroy, parameter_use and from_nested may run concurrently on several threads (a
 *     sweep or a fit makes instances on several threads at once): they must not modify plugin-
 *     global state (a cache they share needs its own lock);
 *   - an instance is immutable after create: state_size, init_state, evaluate, complex_stiffness,
 *     harmonic_stiffness and state_name may be called concurrently on the same instance from
 *     several threads (disjoint batches, disjoint state arrays); they must not write to the
 *     instance or to plugin-global state;
 *   - destroy is called once per instance, after every other call on it has returned;
 *   - the log callback (set_log) may be called from any of these functions, on any thread, at the
 *     same time from several threads: the host's callback is thread safe. A plugin must not log
 *     from evaluate in the normal course of a step (it would slow every step down).
 *
 * What a law is given, and what it is not: evaluate receives the trial deflection u and velocity
 * v of the step end, the support length, the time step and the committed state (the state the
 * law itself wrote at the end of the previous accepted step). It is NOT given the previous
 * deflection u_n, the previous force, the time or the step number: a law that needs them keeps
 * them in its state (e.g. state[0] = u_n). At a hold (u = u_n) a rate-independent law returns the
 * mean of its two one-sided tangents; see sdk/README.md ("Holds and reversals").
 */
#ifndef TRACKDYN_ABI_H
#define TRACKDYN_ABI_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define TRACKDYN_ABI_MAJOR 1
#define TRACKDYN_ABI_MINOR 2
/* The entry point carries the ABI major in its name, so a host never calls an incompatible one. */
#define TRACKDYN_ENTRY_SYMBOL "trackdyn_plugin_abi1"
#define TRACKDYN_ENTRY_PREFIX "trackdyn_plugin_abi"

/* Status codes returned by every plugin function. */
enum {
  TD_OK = 0,
  TD_ERROR_INVALID_PARAMETER = 1, /* a parameter value or combination is not allowed */
  TD_ERROR_NUMERICAL = 2,         /* the update failed (NaN, no local convergence, blow-up) */
  TD_ERROR_UNSUPPORTED = 3,       /* an optional capability is not available for these values */
  TD_ERROR_INTERNAL = 4,          /* anything else, including a caught C++ exception */
  TD_ERROR_NOT_CONVERGED = 5      /* ABI 1.2: an iteration inside the law (a local Newton, a
                                   * root search) did not converge; a host may retry with a
                                   * smaller time step. Older hosts read it as a failure. */
};

/* ABI 1.2: message levels of the log callback. */
enum { TD_LOG_DEBUG = 0, TD_LOG_INFO = 1, TD_LOG_WARNING = 2, TD_LOG_ERROR = 3 };

/* ABI 1.2: the host's log callback. `context` is the pointer the host passed to set_log, `law`
 * the law's name, `text` one NUL-terminated line (both valid only during the call). Thread safe
 * (see the threading rules above). */
typedef void (*td_log_fn)(void* context, int32_t level, const char* law, const char* text);

#define TD_MESSAGE_CAPACITY 512
typedef struct td_message {
  char text[TD_MESSAGE_CAPACITY]; /* NUL-terminated, written by the plugin on error */
} td_message;

/* Kind of a schema entry. */
enum {
  TD_PARAM_REAL = 0,  /* a real number in SI units with inclusive bounds [lower, upper] */
  TD_PARAM_CHOICE = 1 /* one of the '|'-separated words in `choices`; passed as its index */
};

/* One entry of a law's parameter schema. The schema drives scenario validation, error messages,
 * `trackdyn plugins describe`, fitting bounds and the contract tests. */
typedef struct td_param_spec {
  const char* name;     /* key in the scenario, e.g. "k1" */
  const char* unit;     /* SI unit, e.g. "N/m^2" (per unit length of support) */
  const char* doc;      /* one line */
  int32_t kind;         /* TD_PARAM_REAL or TD_PARAM_CHOICE */
  int32_t required;     /* 1: no default, the scenario must give it */
  double default_value; /* REAL: default value; CHOICE: default index */
  double lower;         /* REAL: inclusive lower bound (may be -HUGE_VAL) */
  double upper;         /* REAL: inclusive upper bound (may be +HUGE_VAL) */
  const char* choices;  /* CHOICE: "a|b|c"; REAL: NULL */
} td_param_spec;

/* One batch evaluation: the host calls evaluate once per law group and Newton iteration, for all
 * points of the group. Arrays are contiguous; state arrays hold state_size doubles per point. */
typedef struct td_batch {
  int64_t count;           /* number of points */
  int32_t state_size;      /* doubles of state per point (as returned by state_size) */
  int32_t reserved;        /* zero */
  const double* committed; /* [count*state_size] state at t_n, read only */
  double* trial;           /* [count*state_size] state at t_n+1, written */
  const double* u;         /* [count] trial deflection, m */
  const double* v;         /* [count] trial velocity, m/s */
  const double* length;    /* [count] support length, m */
  double dt;               /* time step t_n+1 - t_n, s (> 0) */
  double* force;           /* [count] out: force, N */
  double* dfdu;            /* [count] out: consistent tangent dF/du of the discrete update, N/m */
  double* dfdv;            /* [count] out: dF/dv, N s/m */
  int64_t failed_index;    /* out: first failing point when the status is not TD_OK, else -1 */
} td_batch;

/* ABI 1.2, optional: one extension of a law — a group of its parameters that adds one effect and
 * that given values switch off, so that the law with the extension off is the law without it (a
 * nested model). `trackdyn fit` and `trackdyn diagnose` read these instead of knowing law names:
 * the diagnosis frees an extension's parameters when the residuals point at its effect, starting
 * from the current fit with the extension off. All strings are static and NUL-terminated.
 *   effect     "frequency_dependence", "amplitude_dependence", "preload_dependence",
 *              "temperature_dependence", or "baseline": parameters a fit of the plain law frees
 *              too, when the condition named in `varies` varies in the data
 *   id         short name of the extension, e.g. "maxwell2", "berg_friction"
 *   parameters comma-separated names (schema names) it frees, e.g. "k3_0,c3_0"
 *   off        comma-separated name=value pairs that switch it off, e.g. "k3_0=0"; "" when any
 *              value is nested (freeing a parameter that was fixed, e.g. P0)
 *   varies     for effect "baseline": the condition ("frequency", "preload", "amplitude",
 *              "temperature") whose variation makes a fit free these, or "" for always; else ""
 *   doc        one line: what it models */
typedef struct td_extension {
  const char* effect;
  const char* id;
  const char* parameters;
  const char* off;
  const char* varies;
  const char* doc;
} td_extension;

/* ABI 1.2, optional: a relation between parameters that every accepted set of values satisfies
 * (the schema's bounds constrain one parameter at a time; a relation constrains several). The
 * host refuses values that violate one with its text (scenarios, `plugins check`), and `trackdyn
 * fit` and `trackdyn diagnose` keep their search inside.
 *   expression  a linear inequality between REAL parameters of the schema:
 *               SUM OP SUM, OP one of <=, <, >=, >; SUM = [+|-] TERM {(+|-) TERM}, TERM = NUMBER,
 *               NAME or NUMBER * NAME (e.g. "gamma <= beta", "-gamma <= beta",
 *               "k_series > k", "k1 + k2 <= 2.5e8")
 *   doc         one line: why it must hold */
typedef struct td_relation {
  const char* expression;
  const char* doc;
} td_relation;

/* ABI 1.2, optional: another law this law contains (it equals that law for some of its values). */
typedef struct td_nesting {
  const char* law; /* the nested law's name, e.g. "zener_preload" */
  const char* doc; /* one line: how it is contained, e.g. "alpha = 1, k_series = k1 + k2" */
} td_nesting;

/* One foundation law. Function pointers marked optional may be NULL. */
typedef struct td_law {
  uint32_t struct_size; /* sizeof(td_law) of the plugin's build */
  uint32_t reserved;
  const char* name;      /* scenario name, e.g. "zener_preload" */
  const char* summary;   /* one line */
  const char* equations; /* a short plain-text summary of the equations, units and options */
  int32_t param_count;
  const td_param_spec* params;

  /* Make an instance from values[param_count] (schema order; CHOICE entries as index). */
  int32_t (*create)(const double* values, void** instance, td_message* message);
  void (*destroy)(void* instance); /* cannot fail: it has no status (the SDK drops exceptions) */
  /* Doubles of state per point (>= 0); constant for an instance. A negative value is a failure
   * (the host refuses the law naming it). */
  int32_t (*state_size)(const void* instance);
  /* Initial (virgin, unloaded) state for count points. */
  int32_t (*init_state)(const void* instance, int64_t count, const double* length, double* state,
                        td_message* message);
  /* The pure update: (committed, u, v, length, dt) -> (trial, force, dfdu, dfdv). */
  int32_t (*evaluate)(const void* instance, td_batch* batch, td_message* message);
  /* Optional: small-amplitude complex stiffness K*(omega) of one support of `length`, linearised
   * about a static force `static_force` (N) on that support. N/m, e^{+i w t}. */
  int32_t (*complex_stiffness)(const void* instance, double omega, double static_force, double length,
                               double* real_part, double* imag_part, td_message* message);
  /* Optional (ABI 1.1): first-harmonic ("describing function") stiffness K = F1/U1 of one support
   * of `length` in the periodic steady state under u = u0 + a sin(omega t) about a static force
   * `static_force` (N), for a displacement amplitude a = `amplitude` (m, > 0). N/m, e^{+i w t}.
   * For laws whose response depends on the amplitude (friction, polynomial springs); the host
   * uses complex_stiffness for laws without it. */
  int32_t (*harmonic_stiffness)(const void* instance, double omega, double static_force, double amplitude,
                                double length, double* real_part, double* imag_part, td_message* message);
  /* ABI 1.2, optional (counts 0 and NULL pointers when absent): the law's extensions and the laws
   * it contains. */
  int32_t extension_count;
  int32_t nesting_count;
  const td_extension* extensions;
  const td_nesting* nestings;
  /* Optional (ABI 1.2): complete `values` (this law's schema order) so that the law reproduces
   * nested law `nesting` (index into nestings) with that law's values `nested_values` (its schema
   * order). On entry `values` holds this law's defaults with the extension parameters the caller
   * chose; the function sets the others, exactly reproducing the nested law when every extension
   * is off and as closely as it can otherwise (e.g. keeping a corner frequency). NULL: the host
   * copies values by parameter name. */
  int32_t (*from_nested)(int32_t nesting, const double* nested_values, double* values, td_message* message);
  /* Optional (ABI 1.2): "name=word,..." choice values a host may set when it uses the law only
   * through complex_stiffness / harmonic_stiffness (fitting to lab tables), because they give the
   * same K* and are cheaper to create (e.g. an exact kernel instead of a fitted one); NULL or "". */
  const char* fit_choices;
  /* ABI 1.2, optional (0 and NULL when absent): relations between parameters (td_relation). */
  int32_t relation_count;
  int32_t reserved_1_2; /* zero */
  const td_relation* relations;
  /* Optional (ABI 1.2): which parameters the law reads when it is created from `values`: sets
   * read[i] = 1 for every schema entry i the constructor reads, 0 for the others, and destroys
   * what it made. TD_OK when the law was made; any other status when it refused the values (read
   * is then incomplete). The host calls it for every combination of the CHOICE parameters and
   * refuses a law that declares a parameter it never reads. NULL: the law cannot tell. */
  int32_t (*parameter_use)(const double* values, uint8_t* read, td_message* message);
  /* Optional (ABI 1.2): a short name for state double `index` (0 <= index < state_size) of an
   * instance, e.g. "u_n" or "z" (static or owned by the instance; NULL for no name). Failure
   * messages of the host and of the contract suite use it. */
  const char* (*state_name)(const void* instance, int32_t index);
  /* Optional (ABI 1.2): the host gives the plugin its log callback (see td_log_fn) once, right
   * after loading, before any create; the plugin keeps (log, context) and reports through it. */
  void (*set_log)(td_log_fn log, void* context);
} td_law;

/* The plugin descriptor returned by the entry point. */
typedef struct td_plugin {
  uint32_t abi_major;         /* TRACKDYN_ABI_MAJOR of the plugin's build */
  uint32_t abi_minor;         /* TRACKDYN_ABI_MINOR of the plugin's build */
  uint32_t struct_size;       /* sizeof(td_plugin) of the plugin's build */
  uint32_t law_struct_size;   /* sizeof(td_law) of the plugin's build */
  const char* plugin_id;      /* e.g. "trackdyn.zener_preload" */
  const char* plugin_version; /* semantic version of the plugin, e.g. "1.0.0" */
  const char* description;
  int32_t law_count;
  const td_law* laws;
} td_plugin;

typedef const td_plugin* (*td_entry_fn)(void);

#ifdef __cplusplus
}
#endif

#endif /* TRACKDYN_ABI_H */
