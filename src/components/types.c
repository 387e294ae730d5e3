/* types.c - the component types ddh knows, by name: the one list a new type joins. */
#include "internal.h"

#include <string.h>

const ddh_ctype *const ddh_ctypes[] = {
    &ddh_type_pmsm,          &ddh_type_pump,      &ddh_type_gearbox, &ddh_type_cylinder,
    &ddh_type_accumulator,   &ddh_type_mass,      &ddh_type_boom,    &ddh_type_check_valve,
    &ddh_type_relief_valve,  &ddh_type_orifice,   &ddh_type_hose,    &ddh_type_tank,
    &ddh_type_holding_valve, &ddh_type_dc_source, &ddh_type_drive,  &ddh_type_ambient,
    &ddh_type_thermal_conductance, &ddh_type_cooler, &ddh_type_battery, &ddh_type_supercapacitor,
    &ddh_type_dc_dc, &ddh_type_brake_chopper, &ddh_type_dc_load, &ddh_type_engine,
    &ddh_type_generator,     &ddh_type_ems,       &ddh_type_excavator, &ddh_type_ls_pump,
    &ddh_type_ls_valve,      &ddh_type_operator,  &ddh_type_swing,
};
const int ddh_nctypes = (int)(sizeof ddh_ctypes / sizeof ddh_ctypes[0]);

const ddh_ctype *ddh_ctype_find(const char *name) {
  for (int i = 0; i < ddh_nctypes; i++) {
    if (strcmp(ddh_ctypes[i]->name, name) == 0) {
      return ddh_ctypes[i];
    }
  }
  return NULL;
}
