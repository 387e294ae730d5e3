/* model.h - model files to compiled models.
 * A ddh_spec is the parsed model file (strings, with their file:line), editable by
 * overrides; ddh_model_compile() validates it, converts every value to SI and
 * precomputes derived constants into an immutable ddh_model that many simulations
 * (threads) may share. */
#ifndef DDH_MODEL_H
#define DDH_MODEL_H

#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif
/* what a public header declares is libddh's interface: the only symbols it exports */
#pragma GCC visibility push(default)

typedef struct ddh_spec ddh_spec;
typedef struct ddh_model ddh_model;

/* The largest model: nodes and components together (a model file is also at most 16 MiB
 * and 1e6 YAML nodes after its aliases). Loading is near-linear up to it. */
#define DDH_MAX_ELEMENTS 100000

/* Parse a YAML model file. On failure *out is NULL and err says where and why. */
ddh_status ddh_spec_load(const char *path, ddh_spec **out, ddh_error *err);
/* Parse a model from a string; `name` is used in messages in place of a path. */
ddh_status ddh_spec_load_string(const char *text, const char *name, ddh_spec **out,
                                ddh_error *err);
void ddh_spec_free(ddh_spec *spec);

/* Override one value: "payload.mass=200kg", "p1.drain=line_b", "scenario.duration=20 s",
 * "scenario.motor_speed=[[0 s,0 rpm],[1 s,500 rpm]]". Checked fully at compile time. */
ddh_status ddh_spec_set(ddh_spec *spec, const char *assignment, ddh_error *err);

/* The spec in its flat form, every value a bare SI number: "@node NAME" and
 * "@component NAME" lines, then one NAME.KEY=VALUE line per entry (what an FMU carries:
 * read without YAML or a unit database). Overrides already applied are included. */
ddh_status ddh_spec_write_flat(const ddh_spec *spec, FILE *f, ddh_error *err);
/* Read the flat form (ddh_spec_write_flat); `name` is used in messages. */
ddh_status ddh_spec_load_flat(const char *text, const char *name, ddh_spec **out,
                              ddh_error *err);

/* Validate and compile. The spec may be freed afterwards. */
ddh_status ddh_model_compile(const ddh_spec *spec, ddh_model **out, ddh_error *err);
void ddh_model_free(ddh_model *model);

/* Convenience: load + overrides + compile. */
ddh_status ddh_model_load(const char *path, const char *const *sets, int nsets,
                          ddh_model **out, ddh_error *err);

/* --- Introspection of a compiled model --- */
int ddh_model_node_count(const ddh_model *m);
const char *ddh_model_node_name(const ddh_model *m, int i);
/* "hydraulic" (the state is a pressure [Pa]), "dc" (a voltage [V]) or "rotational" (a
 * shaft's speed [rad/s]); NULL if no node i */
const char *ddh_model_node_domain(const ddh_model *m, int i);
/* what the summaries call node i's state and its unit, as in the JSON keys p_min_Pa,
 * v_min_V, w_min_rad_s: "p" "Pa", "v" "V", "w" "rad_s"; NULLs if no node i */
void ddh_model_node_quantity(const ddh_model *m, int i, const char **symbol, const char **unit);
int ddh_model_component_count(const ddh_model *m);
const char *ddh_model_component_name(const ddh_model *m, int i);
const char *ddh_model_component_type(const ddh_model *m, int i);
int ddh_model_component_index(const ddh_model *m, const char *name); /* -1 if absent */
/* The zones of a machine: the parts of its netlist joined by hydraulic nodes, shafts,
 * loads and references (a DDH unit with its drive), not by DC nodes. A component's zone,
 * 0 .. ddh_zone_count - 1, or -1 for one on DC nodes alone (a source on the bus). */
int ddh_zone_count(const ddh_model *m);
int ddh_component_zone(const ddh_model *m, int i);
/* The cylinder an analysis takes: the one named (NULL: the model's only one; a model with
 * several asks for a name), its component index in *index. */
ddh_status ddh_model_cylinder(const ddh_model *m, const char *name, int *index, ddh_error *err);
/* The node (or component, for shaft and load ports) a component's port names: "line_a" for
 * ("acc_a", "port"); NULL if the component has no such port or it is unset. */
const char *ddh_model_component_port(const ddh_model *m, int i, const char *port);
/* A compiled parameter in SI: "payload.mass", "p1.displacement", "fluid.viscosity",
 * "line_a.volume". Returns DDH_ERR_KEY if unknown. */
ddh_status ddh_model_param(const ddh_model *m, const char *key, double *value);
/* SI unit of a parameter ("Pa", "m3", "" dimensionless), or NULL if there is no such key */
const char *ddh_model_param_unit(const ddh_model *m, const char *key);
double ddh_model_duration(const ddh_model *m); /* scenario duration [s] */
const char *ddh_model_name(const ddh_model *m);        /* the file's name: ("" if none) */
const char *ddh_model_description(const ddh_model *m); /* its description: ("" if none) */
int ddh_model_state_count(const ddh_model *m);
/* The structure of the Jacobian the integrators use (docs/numerics.md): entries of its
 * pattern, finite-difference column groups, independent blocks, the largest block. */
typedef struct ddh_structure {
  int states, entries, groups, blocks, largest_block;
} ddh_structure;
ddh_structure ddh_model_structure(const ddh_model *m);

/* --- The parameter tables (the same ones the parser uses) --- */
/* Component and section types: "fluid", "environment", "solver", "scenario", "node",
 * then "pmsm", "pump", ... Returns NULL past the end. */
const char *ddh_type_name(int i);
const char *ddh_type_summary(int i);
int ddh_type_index(const char *name); /* -1 if unknown */
int ddh_type_param_count(int type);
typedef struct ddh_param_info {
  const char *name;    /* key in the model file */
  const char *kind;    /* "value", "node", "shaft", "load", "table", "text" */
  const char *si_unit; /* unit of the SI value ("" = dimensionless) */
  const char *unit;    /* unit values are shown in (e.g. "cm3/rev") */
  double def;          /* default in SI (NaN: none) */
  double min, max;     /* allowed range in SI */
  int min_open, max_open; /* 1 if the bound itself is excluded */
  int required;        /* 1 if it must be given */
  const char *doc;     /* meaning */
} ddh_param_info;
ddh_status ddh_type_param(int type, int i, ddh_param_info *info);
/* The inputs a component type takes while it runs: ddh_set_input(m, d, "NAME.key", v), and
 * the FMU's input NAME.variable where it has one. */
int ddh_type_input_count(int type);
typedef struct ddh_input_info {
  const char *key;      /* after "NAME." in ddh_set_input */
  const char *variable; /* the co-simulation input after "NAME." (NULL: not an FMU input) */
  const char *si_unit;  /* unit of the value */
  const char *doc;      /* meaning */
  const char *when;     /* "always", "open loop" (no drive in the loop) or "with drives" */
} ddh_input_info;
ddh_status ddh_type_input(int type, int i, ddh_input_info *info);
/* Default, min and max of every parameter of a type in its display unit (info.unit), for
 * listings; n must be ddh_type_param_count(type). */
ddh_status ddh_type_params_shown(int type, double *def, double *min, double *max, int n);

/* --- Units at the edges (UDUNITS-2, with the aliases rev, Nm, cc, deg) --- */
/* "10 ms" -> 0.01 for si_unit "s"; a bare number is taken as SI. */
ddh_status ddh_parse_quantity(const char *text, const char *si_unit, double *out,
                              ddh_error *err);
/* Convert v from one unit to another ("Pa" -> "MPa"). */
ddh_status ddh_convert(double v, const char *from, const char *to, double *out);

#pragma GCC visibility pop
#ifdef __cplusplus
}
#endif
#endif
