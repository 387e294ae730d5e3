/* python/ddh/_cdef.h - made by scripts/gen-cdef from include/ddh/: do not edit */
typedef unsigned long size_t;
typedef enum ddh_status {
DDH_OK = 0, DDH_ERR_IO = 1, DDH_ERR_SYNTAX = 2, DDH_ERR_KEY = 3, DDH_ERR_UNIT = 4, DDH_ERR_RANGE = 5, DDH_ERR_NETLIST = 6, DDH_ERR_NOMEM = 7, DDH_ERR_SOLVER = 8, DDH_ERR_ARG = 9, DDH_ERR_ABORTED = 10,
} ddh_status;
const char *ddh_status_string(ddh_status s);
typedef struct ddh_error {
ddh_status status;
char msg[1024];
} ddh_error;
const char *ddh_version(void);
typedef struct _IO_FILE FILE;
typedef struct ddh_spec ddh_spec;
typedef struct ddh_model ddh_model;
ddh_status ddh_spec_load(const char *path, ddh_spec **out, ddh_error *err);
ddh_status ddh_spec_load_string(const char *text, const char *name, ddh_spec **out,
ddh_error *err);
void ddh_spec_free(ddh_spec *spec);
ddh_status ddh_spec_set(ddh_spec *spec, const char *assignment, ddh_error *err);
ddh_status ddh_spec_write_flat(const ddh_spec *spec, FILE *f, ddh_error *err);
ddh_status ddh_spec_load_flat(const char *text, const char *name, ddh_spec **out,
ddh_error *err);
ddh_status ddh_model_compile(const ddh_spec *spec, ddh_model **out, ddh_error *err);
void ddh_model_free(ddh_model *model);
ddh_status ddh_model_load(const char *path, const char *const *sets, int nsets,
ddh_model **out, ddh_error *err);
int ddh_model_node_count(const ddh_model *m);
const char *ddh_model_node_name(const ddh_model *m, int i);
const char *ddh_model_node_domain(const ddh_model *m, int i);
void ddh_model_node_quantity(const ddh_model *m, int i, const char **symbol, const char **unit);
int ddh_model_component_count(const ddh_model *m);
const char *ddh_model_component_name(const ddh_model *m, int i);
const char *ddh_model_component_type(const ddh_model *m, int i);
int ddh_model_component_index(const ddh_model *m, const char *name);
int ddh_zone_count(const ddh_model *m);
int ddh_component_zone(const ddh_model *m, int i);
ddh_status ddh_model_cylinder(const ddh_model *m, const char *name, int *index, ddh_error *err);
const char *ddh_model_component_port(const ddh_model *m, int i, const char *port);
ddh_status ddh_model_param(const ddh_model *m, const char *key, double *value);
const char *ddh_model_param_unit(const ddh_model *m, const char *key);
double ddh_model_duration(const ddh_model *m);
const char *ddh_model_name(const ddh_model *m);
const char *ddh_model_description(const ddh_model *m);
int ddh_model_state_count(const ddh_model *m);
typedef struct ddh_structure {
int states, entries, groups, blocks, largest_block;
} ddh_structure;
ddh_structure ddh_model_structure(const ddh_model *m);
const char *ddh_type_name(int i);
const char *ddh_type_summary(int i);
int ddh_type_index(const char *name);
int ddh_type_param_count(int type);
typedef struct ddh_param_info {
const char *name;
const char *kind;
const char *si_unit;
const char *unit;
double def;
double min, max;
int min_open, max_open;
int required;
const char *doc;
} ddh_param_info;
ddh_status ddh_type_param(int type, int i, ddh_param_info *info);
int ddh_type_input_count(int type);
typedef struct ddh_input_info {
const char *key;
const char *variable;
const char *si_unit;
const char *doc;
const char *when;
} ddh_input_info;
ddh_status ddh_type_input(int type, int i, ddh_input_info *info);
ddh_status ddh_type_params_shown(int type, double *def, double *min, double *max, int n);
ddh_status ddh_parse_quantity(const char *text, const char *si_unit, double *out,
ddh_error *err);
ddh_status ddh_convert(double v, const char *from, const char *to, double *out);
typedef struct _IO_FILE FILE;
typedef struct ddh_data ddh_data;
typedef struct ddh_run_opts {
double rtol;
double every;
double t_end;
double max_step;
} ddh_run_opts;
ddh_status ddh_data_create(const ddh_model *m, ddh_data **out, ddh_error *err);
void ddh_data_free(ddh_data *d);
ddh_status ddh_reset(const ddh_model *m, ddh_data *d, const ddh_run_opts *opts,
ddh_error *err);
ddh_status ddh_advance(const ddh_model *m, ddh_data *d, double t, ddh_error *err);
double ddh_time(const ddh_data *d);
typedef int (*ddh_sample_fn)(void *user, double t, const double *y, int ny);
ddh_status ddh_simulate(const ddh_model *m, ddh_data *d, const ddh_run_opts *opts,
ddh_sample_fn fn, void *user, ddh_error *err);
typedef struct ddh_samples {
long rows, cap;
int ny;
double *y;
int failed;
} ddh_samples;
int ddh_samples_store(void *samples, double t, const double *y, int ny);
void ddh_samples_free(ddh_samples *s);
ddh_status ddh_set_input(const ddh_model *m, ddh_data *d, const char *key, double value);
int ddh_output_count(const ddh_model *m);
const char *ddh_output_name(const ddh_model *m, int i);
int ddh_output_index(const ddh_model *m, const char *name);
const char *ddh_output_unit(const ddh_model *m, int i);
ddh_status ddh_outputs(const ddh_model *m, ddh_data *d, double *y);
typedef struct ddh_solver_stats {
long steps, rhs_evals, jac_evals, lin_rhs_evals, err_test_fails, nonlin_fails;
long events, reinits;
double wall_s;
int method;
double fixed_step;
} ddh_solver_stats;
enum { DDH_METHOD_BDF = 1, DDH_METHOD_SDIRK = 2, DDH_METHOD_ESDIRK = 3 };
const char *ddh_method_name(int method);
ddh_status ddh_solver_stats_get(const ddh_data *d, ddh_solver_stats *s);
ddh_status ddh_node_stats(const ddh_model *m, const ddh_data *d, int i, double *p_min,
double *p_max, double *p_final, double *cavitation_s);
double ddh_node_air_release_s(const ddh_model *m, const ddh_data *d, int i);
typedef struct ddh_rating_stat {
const char *component, *name, *unit;
int above;
double limit;
double worst;
double time_beyond;
double first;
} ddh_rating_stat;
int ddh_rating_count(const ddh_model *m);
ddh_status ddh_rating_get(const ddh_model *m, const ddh_data *d, int k, ddh_rating_stat *out);
double ddh_oil_mass(const ddh_model *m, ddh_data *d);
typedef struct ddh_energy {
double electrical_in;
double regenerated;
double shaft;
double hydraulic;
double potential_change;
double stored_change;
double boundary;
double losses;
double residual;
double fuel;
} ddh_energy;
ddh_status ddh_energy_get(const ddh_model *m, ddh_data *d, ddh_energy *e);
int ddh_energy_item_count(const ddh_model *m);
const char *ddh_energy_item_name(const ddh_model *m, int i);
const char *ddh_energy_item_kind(const ddh_model *m, int i);
double ddh_energy_item_value(const ddh_model *m, const ddh_data *d, int i);
typedef struct ddh_ctrl_status {
int active;
int mode;
int fault;
const char *fault_name;
unsigned faults;
double t_detect;
double x_detect;
int homings;
double drift;
double x_sensorless;
int balances;
double warmup_start, warmup_s, warmup_J, warmup_from_K, warmup_to_K;
} ddh_ctrl_status;
ddh_status ddh_ctrl_status_get(const ddh_model *m, const ddh_data *d, ddh_ctrl_status *s);
int ddh_drive_count(const ddh_model *m);
const char *ddh_drive_name(const ddh_model *m, int i);
ddh_status ddh_drive_status_get(const ddh_model *m, const ddh_data *d, int i, ddh_ctrl_status *s);
size_t ddh_state_size(const ddh_model *m);
ddh_status ddh_state_save(const ddh_model *m, const ddh_data *d, void *buf, size_t size);
ddh_status ddh_state_check(const ddh_model *m, const void *buf, size_t size, ddh_error *err);
ddh_status ddh_state_restore(const ddh_model *m, ddh_data *d, const void *buf, size_t size,
ddh_error *err);
typedef struct ddh_csv ddh_csv;
ddh_status ddh_csv_open(const ddh_model *m, const char *path, ddh_csv **out, ddh_error *err);
ddh_status ddh_csv_row(ddh_csv *w, double t, const double *y);
ddh_status ddh_csv_commit(ddh_csv *w, ddh_error *err);
void ddh_csv_abort(ddh_csv *w);
typedef struct ddh_mat ddh_mat;
ddh_status ddh_mat_open(const ddh_model *m, const char *path, ddh_mat **out, ddh_error *err);
ddh_status ddh_mat_row(ddh_mat *w, double t, const double *y);
ddh_status ddh_mat_commit(ddh_mat *w, ddh_data *d, ddh_error *err);
void ddh_mat_abort(ddh_mat *w);
ddh_status ddh_summary_json(const ddh_model *m, ddh_data *d, FILE *f);
char *ddh_summary_json_string(const ddh_model *m, ddh_data *d);
void ddh_free(void *p);
typedef struct ddh_ddh_topology {
int p1, p2, cylinder;
int node_a, node_b, node_c;
double stroke;
double a1;
double ra;
double rq;
} ddh_ddh_topology;
ddh_status ddh_ddh_find(const ddh_model *m, ddh_ddh_topology *t, ddh_error *err);
ddh_status ddh_ddh_find_cylinder(const ddh_model *m, const char *cylinder, ddh_ddh_topology *t,
ddh_error *err);
extern const char *const ddh_leakage_case_name[4];
extern const int ddh_leakage_case_drain[4][2];
typedef struct ddh_leakage_volumes {
double up, down, total;
} ddh_leakage_volumes;
ddh_leakage_volumes ddh_leakage_analytic(const ddh_ddh_topology *t, int which_case, double eta);
typedef struct ddh_leakage_pump {
double p_peak;
double p_mean;
double t_above;
double t_above_short;
double t_above_longest;
double limit, limit_short;
} ddh_leakage_pump;
typedef struct ddh_leakage_run {
ddh_leakage_pump pump[2];
double drift_a, drift_b;
double dv_up, dv_down;
double stroke_up, stroke_down;
int cycles;
double drift_a_cycle[50];
double drift_b_cycle[50];
int stable;
int ok;
char reason[200];
} ddh_leakage_run;
ddh_status ddh_leakage_simulate(const char *path, const char *const *sets, int nsets,
int which_case, ddh_leakage_run *out, ddh_error *err);
ddh_status ddh_leakage_simulate_cycles(const char *path, const char *const *sets, int nsets,
int which_case, int cycles, double max_over,
ddh_leakage_run *out, ddh_error *err);
ddh_status ddh_leakage_simulate_unit(const char *path, const char *const *sets, int nsets,
const char *cylinder, int which_case, int cycles,
double max_over, ddh_leakage_run *out, ddh_error *err);
enum { DDH_PHASE_LIFT, DDH_PHASE_LOWER, DDH_PHASE_HOLD, DDH_PHASE_TOTAL, DDH_PHASES };
extern const char *const ddh_phase_name[DDH_PHASES];
enum {
DDH_LOSS_MACHINE,
DDH_LOSS_CONVERTER,
DDH_LOSS_PUMP_VOL,
DDH_LOSS_PUMP_HM,
DDH_LOSS_CYLINDER,
DDH_LOSS_THROTTLING,
DDH_LOSS_RELIEF,
DDH_LOSS_ACCUMULATOR,
DDH_LOSS_SUPPLY,
DDH_LOSS_STORAGE,
DDH_LOSS_BRAKE,
DDH_LOSS_ENGINE,
DDH_LOSS_VALVE,
DDH_LOSS_COMPENSATOR,
DDH_LOSS_MECHANICAL,
DDH_LOSS_GROUPS
};
extern const char *const ddh_loss_group_name[DDH_LOSS_GROUPS];
typedef struct ddh_audit_phase {
double duration;
double travel;
double e_electrical;
double e_dc_in;
double e_regen;
double e_mech;
double e_hydr;
double e_pot;
double loss[DDH_LOSS_GROUPS];
double other;
double eff_total;
double eff_machine;
double eff_hydromech;
} ddh_audit_phase;
typedef struct ddh_audit {
ddh_audit_phase ph[DDH_PHASES];
int simulated;
int cylinder;
int zone;
} ddh_audit;
ddh_status ddh_audit_simulate(const ddh_model *m, const ddh_run_opts *opts, double v_threshold,
ddh_audit *out, ddh_error *err);
ddh_status ddh_audit_simulate_zone(const ddh_model *m, const ddh_run_opts *opts,
double v_threshold, const char *cylinder, ddh_audit *out,
ddh_error *err);
typedef struct ddh_cycle_cyl {
int cylinder;
int tracker;
int rotary;
double stroke;
double took, returned;
double peak_power;
double peak_speed;
double ref_speed;
double pos_min, pos_max;
double err_max, err_rms;
} ddh_cycle_cyl;
typedef struct ddh_cycle_motor {
int motor;
double peak_torque;
double rms_torque;
double peak_speed;
double peak_power;
} ddh_cycle_motor;
typedef struct ddh_cycle {
double duration;
double source;
double delivered;
double fuel, fuel_volume;
double electrical_in, regenerated;
double peak_source_power;
double potential, stored, boundary, residual;
double loss[DDH_LOSS_GROUPS];
int ncyl;
ddh_cycle_cyl *cyl;
int nmotor;
ddh_cycle_motor *motor;
double *p_min, *p_max;
int nt;
double *t, *source_t;
double *demand_t;
} ddh_cycle;
ddh_status ddh_cycle_run(const ddh_model *m, const ddh_run_opts *opts, ddh_cycle *out,
ddh_error *err);
void ddh_cycle_free(ddh_cycle *c);
typedef struct ddh_machine_zone {
int cylinder;
double dc_in, dc_out;
double loss[DDH_LOSS_GROUPS];
double stored;
} ddh_machine_zone;
typedef struct ddh_machine_audit {
double duration;
double interval;
int nzones;
ddh_machine_zone *zone;
double electrical;
double taken_back;
double fuel;
double fuel_mass, fuel_volume;
double bus_loss[DDH_LOSS_GROUPS];
double bus_stored;
double mech_stored;
double mech_boundary;
double soc0, soc1;
double regenerated;
double reused;
double retaken;
double supplied;
double residual;
} ddh_machine_audit;
ddh_status ddh_machine_audit_simulate(const ddh_model *m, const ddh_run_opts *opts,
ddh_machine_audit *out, ddh_error *err);
void ddh_machine_audit_free(ddh_machine_audit *a);
typedef struct ddh_thermal_opts {
int max_cycles;
double max_time;
double rate;
double limit;
double ambient;
double conductance;
double heat_capacity;
} ddh_thermal_opts;
typedef struct ddh_thermal_node {
const char *name;
double t_start;
double t_end;
double t_eq;
double t95;
char name_buf[64];
} ddh_thermal_node;
typedef struct ddh_thermal_result {
int cycles;
int settled;
double cycle, time;
int nnodes;
ddh_thermal_node *node;
double *trace;
int oil;
double ambient;
double loss_power;
double oil_heat;
double limit;
double cooling;
int method;
int runs;
double conductance, heat_capacity;
} ddh_thermal_result;
ddh_status ddh_thermal_simulate(const char *path, const char *const *sets, int nsets,
const ddh_thermal_opts *opts, ddh_thermal_result *out,
ddh_error *err);
void ddh_thermal_result_free(ddh_thermal_result *r);
typedef struct ddh_series {
int n;
const double *t, *torque, *speed, *position, *p_cap, *p_rod, *voltage, *current;
double mass;
double gravity;
double a1, a3;
double p_ambient;
} ddh_series;
ddh_status ddh_audit_series(const ddh_series *s, double v_threshold, ddh_audit *out,
ddh_error *err);
typedef struct ddh_sweep_result {
int ok;
char error[1024];
int nnodes;
double *p_min, *p_max;
double final_position;
double max_position;
ddh_energy energy;
long steps;
double wall_s;
} ddh_sweep_result;
void ddh_sweep_point(ddh_spec *spec, const char *const *sets, int nsets, ddh_sweep_result *r);
void ddh_sweep_result_free(ddh_sweep_result *r);
void ddh_sweep_point_cylinder(ddh_spec *spec, const char *const *sets, int nsets,
const char *cylinder, ddh_sweep_result *r);
typedef struct ddh_fit_target {
const char *output;
const double *t, *y;
int n;
double sigma;
} ddh_fit_target;
enum { DDH_FIT_DETERMINED = 0,
DDH_FIT_AT_BOUND = 1,
DDH_FIT_NO_EFFECT = 2 };
typedef struct ddh_fit_result {
int np;
double initial[16], value[16];
double ci95[16];
int quality[16];
int samples_used;
int samples_outside;
double t_end;
double rms_before, rms_after;
int iterations;
long simulations;
int converged;
char message[256];
} ddh_fit_result;
typedef void (*ddh_fit_progress_fn)(void *user, int iteration, double rms, long simulations);
ddh_status ddh_fit(const char *path, const char *const *sets, int nsets,
const char *const *params, int np, const ddh_fit_target *targets, int nt,
ddh_fit_progress_fn progress, void *user, ddh_fit_result *out,
ddh_error *err);
typedef struct ddh_catalog_pump {
char name[64], series[96];
double displacement;
double min_speed, max_speed;
double max_pressure;
double drain_limit;
} ddh_catalog_pump;
ddh_status ddh_catalog_load(const char *path, ddh_catalog_pump **out, int *n, ddh_error *err);
typedef struct ddh_size_opts {
double speed;
double a_lo, a_hi;
double b_lo, b_hi;
double index;
double eta_hm;
int same_series;
const char *cylinder;
double travel;
} ddh_size_opts;
typedef struct ddh_size_pair {
int p1, p2;
double rq, mismatch;
double speed;
int speed_ok;
} ddh_size_pair;
typedef struct ddh_size_result {
int cylinder;
double ra, a1, a3, stroke;
double load_force;
int npairs;
ddh_size_pair pair[32];
int best;
double p_cap;
double dv_b, acc_b_volume, acc_b_precharge;
double dv_a, acc_a_volume, acc_a_precharge;
double torque, motor_speed;
double eta_hm;
double rated_torque, max_torque, max_speed;
int ok;
char verdict[512];
} ddh_size_result;
ddh_status ddh_size(const ddh_model *m, const ddh_catalog_pump *cat, int ncat,
const ddh_size_opts *o, ddh_size_result *r, ddh_error *err);
typedef struct ddh_size_machine_opts {
double shift;
double soc_window;
double v_low;
double a_lo, a_hi, b_lo, b_hi;
double index;
double eta_hm;
int same_series;
const ddh_run_opts *run;
} ddh_size_machine_opts;
typedef struct ddh_size_unit {
int cylinder;
int has_unit;
double speed;
double travel;
double a_lo, a_hi, b_lo, b_hi;
int sized;
ddh_size_result size;
} ddh_size_unit;
typedef struct ddh_size_motor {
ddh_cycle_motor run;
double max_torque, rated_torque, max_speed;
int ok;
} ddh_size_motor;
typedef struct ddh_size_machine {
ddh_cycle cycle;
int nunits, nmotors;
ddh_size_unit *unit;
ddh_size_motor *motor;
double cycles;
double demand;
double demand_mean, demand_peak;
double buffer;
double shift_energy;
double bus_voltage;
double battery_capacity;
double battery_peak_current;
double supercap;
double fuel_shift;
int ok;
} ddh_size_machine;
ddh_status ddh_size_machine_run(const ddh_model *m, const ddh_catalog_pump *cat, int ncat,
const ddh_size_machine_opts *o, ddh_size_machine *out,
ddh_error *err);
void ddh_size_machine_free(ddh_size_machine *s);
double ddh_accumulator_volume(double dv, double p0, double p_lo, double p_hi, double n);
double ddh_standard_accumulator(double v);
ddh_status ddh_csv_read(const char *path, int ncols, const char *const *names,
const char *const *units, const char *const *si_units, double **cols,
int *nrows, ddh_error *err);
int ddh_nice_ticks(double lo, double hi, int max_ticks, double *ticks, int cap, double *step);
void ddh_tick_label(double v, double step, char *buf, int n);
typedef struct ddh_plot_line {
const double *x, *y;
int n;
const char *label;
int dashed;
} ddh_plot_line;
typedef struct ddh_plot_panel {
const char *ylabel;
ddh_plot_line line[8];
int nlines;
} ddh_plot_panel;
int ddh_plot_format(const char *path);
ddh_status ddh_plot_panels(const char *path, const char *title, const char *xlabel,
const ddh_plot_panel *panels, int npanels, int width, int height,
ddh_error *err);
typedef struct ddh_sankey_band {
const char *label;
double value;
} ddh_sankey_band;
ddh_status ddh_plot_sankey(const char *path, const char *title, const char *input_label,
double input, const ddh_sankey_band *losses, int nlosses,
const char *output_label, double output, int width, int height,
ddh_error *err);
typedef struct _IO_FILE FILE;
typedef struct ddh_fmu_opts {
int fmi;
_Bool with_controller;
const char *binary;
} ddh_fmu_opts;
ddh_status ddh_fmu_export(const char *model_path, const char *const *sets, int nsets,
const char *out_path, const ddh_fmu_opts *opts, ddh_error *err);
ddh_status ddh_fmu_variables_markdown(const ddh_model *m, _Bool with_controller, FILE *f);
ddh_status ddh_fmu_model_description(const ddh_model *m, const char *identifier,
const char *token, const ddh_fmu_opts *opts, FILE *f,
ddh_error *err);
typedef struct _IO_FILE FILE;
typedef struct ddh_outfile ddh_outfile;
ddh_status ddh_outfile_open(const char *path, ddh_outfile **out, ddh_error *err);
FILE *ddh_outfile_stream(ddh_outfile *of);
const char *ddh_outfile_path(const ddh_outfile *of);
ddh_status ddh_outfile_commit(ddh_outfile *of, ddh_error *err);
void ddh_outfile_abort(ddh_outfile *of);
void ddh_outfile_track(const char *path, int dir);
void ddh_outfile_forget(const char *path);
void ddh_outfile_cleanup(void);
int ddh_same_file(const char *a, const char *b);
