/* Fulcrum C API: the rigid-body engine and the YAML scenario simulator behind
 * plain C handles (C99; also valid C++). Link with -lfulcrum_c only.
 *
 * Conventions (docs/conventions.md): SI units; q has nq entries, v, tau, a,
 * qdd have nv entries; floating base q = [p (3), quaternion w x y z, joints],
 * v = [w_B (3), v_B (3), joints] in root-body axes; nv x nv matrices are
 * row-major. Every array is owned by the caller and must hold the stated size.
 *
 * Errors: every call that can fail returns 0 on success and non-zero on
 * failure, with a one-line message in fulcrum_last_error() (per thread; it
 * keeps the message of this thread's last failed call). Calls that return a
 * handle return NULL on failure; the loaders also copy the message into the
 * caller's buffer (as MuJoCo's mj_loadXML). Queries that return a count return
 * -1 on a NULL handle, queries that return a double return NaN.
 *
 * Threads: a model may be shared by threads (it is never modified; a sim's
 * model too, while no thread steps or frees that sim). A data or sim handle must
 * be used by one thread at a time: the caller serialises every call on it
 * (queries included: they read state a step writes), as with MuJoCo's mjData.
 * Different handles may be used by different threads at once. The C API takes
 * no lock itself (the Python module's Simulation does). Nothing here allocates
 * per algorithm call, per step or per state hash (but for the message of a
 * failure). */
#ifndef FULCRUM_FULCRUM_H
#define FULCRUM_FULCRUM_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Exported symbols (the library hides everything else). */
#if defined(_WIN32)
#define FULCRUM_C_API
#elif defined(__GNUC__) || defined(__clang__)
#define FULCRUM_C_API __attribute__((visibility("default")))
#else
#define FULCRUM_C_API
#endif

/* Status codes (any non-zero value is a failure). */
#define FULCRUM_OK 0
#define FULCRUM_ERROR 1      /* bad argument, NULL handle, wrong size, non-finite input */
#define FULCRUM_DIVERGED 2   /* the simulation stopped being finite or exceeded its guard */

/* Actuator modes (fulcrum::ActuatorMode). */
#define FULCRUM_ACTUATOR_PASSIVE 0
#define FULCRUM_ACTUATOR_TORQUE 1    /* command: torque [N m] (or force [N]) */
#define FULCRUM_ACTUATOR_VELOCITY 2  /* command: desired velocity w_d [rad/s] */
#define FULCRUM_ACTUATOR_POSITION 3  /* command: desired position q_d, rate: qdot_d */

/* Sole contact status (fulcrum::sim::FootContact). */
#define FULCRUM_CONTACT_LIFTED 0
#define FULCRUM_CONTACT_TOUCHING 1
#define FULCRUM_CONTACT_SLIDING 2
#define FULCRUM_CONTACT_PARTIAL 3

/* The name of a FULCRUM_CONTACT_* status: "lifted", "touching", "sliding",
 * "partial" (the names Python, the CLI and the logs use); "unknown" otherwise. */
FULCRUM_C_API const char* fulcrum_contact_status_name(int status);

/* Size of a buffer that holds a state hash ("0x" + 16 hex digits + NUL). */
#define FULCRUM_HASH_SIZE 19

typedef struct fulcrum_model fulcrum_model;
typedef struct fulcrum_data fulcrum_data;
typedef struct fulcrum_sim fulcrum_sim;

/* ---- library --------------------------------------------------------------- */

/* The library's version, "MAJOR.MINOR.PATCH" (fulcrum/version.h). */
FULCRUM_C_API const char* fulcrum_version(void);
/* The message of this thread's last failed call ("" if none). */
FULCRUM_C_API const char* fulcrum_last_error(void);

/* ---- models -------------------------------------------------------------- */

/* Loads a URDF file; floating != 0 adds a free-flyer at the root link. NULL on
 * failure, with the message in err (if err != NULL, truncated to err_size) and
 * in fulcrum_last_error(). */
FULCRUM_C_API fulcrum_model* fulcrum_model_load_urdf(const char* path, int floating, char* err, size_t err_size);
/* Frees a model from fulcrum_model_load_urdf (NULL: nothing). A sim's model
 * (fulcrum_sim_model) belongs to its sim: freeing it here does nothing. */
FULCRUM_C_API void fulcrum_model_free(fulcrum_model* m);

FULCRUM_C_API int fulcrum_model_nq(const fulcrum_model* m);       /* configuration size */
FULCRUM_C_API int fulcrum_model_nv(const fulcrum_model* m);       /* velocity size */
FULCRUM_C_API int fulcrum_model_nbodies(const fulcrum_model* m);  /* moving bodies */
FULCRUM_C_API int fulcrum_model_floating(const fulcrum_model* m); /* 1 floating base, 0 fixed, -1 NULL */
/* Movable joints (free-flyer excluded), engine order. */
FULCRUM_C_API int fulcrum_model_njoints(const fulcrum_model* m);
/* Name of joint j, NULL when out of range. Valid while the model lives. */
FULCRUM_C_API const char* fulcrum_model_joint_name(const fulcrum_model* m, int j);
/* Index of joint j's entry in q / in v; -1 when out of range. */
FULCRUM_C_API int fulcrum_model_joint_qindex(const fulcrum_model* m, int j);
FULCRUM_C_API int fulcrum_model_joint_vindex(const fulcrum_model* m, int j);
/* Index of the joint named name, -1 when absent. */
FULCRUM_C_API int fulcrum_model_joint_index(const fulcrum_model* m, const char* name);
/* Total mass [kg] (every link, world-welded ones included). */
FULCRUM_C_API double fulcrum_model_mass(const fulcrum_model* m);
/* Gravity (world axes) into g[3]. */
FULCRUM_C_API int fulcrum_model_gravity(const fulcrum_model* m, double g[3]);
/* Sets a loaded model's gravity [m/s^2] (world axes; finite entries) for the
 * algorithms. A sim's model (fulcrum_sim_model) is read-only: a simulation's
 * gravity is its scenario's physics.gravity. FULCRUM_ERROR otherwise. */
FULCRUM_C_API int fulcrum_model_set_gravity(fulcrum_model* m, const double g[3]);
/* Neutral configuration (zero joints, identity base orientation) into q[nq]. */
FULCRUM_C_API int fulcrum_model_neutral(const fulcrum_model* m, double* q);

/* ---- algorithm workspaces and algorithms ---------------------------------- */

/* Workspace for one model (preallocated buffers); NULL on failure. The model
 * must outlive it. */
FULCRUM_C_API fulcrum_data* fulcrum_data_new(const fulcrum_model* m);
FULCRUM_C_API void fulcrum_data_free(fulcrum_data* d);

/* Forward dynamics (ABA): qdd[nv] from q[nq], v[nv], tau[nv]. For a floating
 * base tau[0:6] is ignored; qdd[0:6] = d/dt [w_B; v_B]. */
FULCRUM_C_API int fulcrum_aba(const fulcrum_model* m, fulcrum_data* d, const double* q, const double* v, const double* tau, double* qdd);
/* Inverse dynamics (RNEA): tau[nv] = M a + C v + g (+ armature a + damping v). */
FULCRUM_C_API int fulcrum_rnea(const fulcrum_model* m, fulcrum_data* d, const double* q, const double* v, const double* a, double* tau);
/* Joint-space inertia matrix (CRBA, armature on the diagonal) into M[nv*nv],
 * row-major, both triangles. */
FULCRUM_C_API int fulcrum_crba(const fulcrum_model* m, fulcrum_data* d, const double* q, double* M);
/* Centre of mass, its velocity and the centroidal momentum hg = [L_G; p]
 * (angular momentum about the CoM, linear momentum), world axes. Any output
 * may be NULL. */
FULCRUM_C_API int fulcrum_centroidal(const fulcrum_model* m, fulcrum_data* d, const double* q, const double* v,
                       double com[3], double vcom[3], double hg[6]);

/* ---- scenario simulations -------------------------------------------------- */

/* Loads a YAML scenario (the file `fulcrum run` takes) and builds its world at
 * step 0 with the scenario's own controller. NULL on failure (message in err
 * and fulcrum_last_error()). */
FULCRUM_C_API fulcrum_sim* fulcrum_sim_load(const char* scenario_path, char* err, size_t err_size);
FULCRUM_C_API void fulcrum_sim_free(fulcrum_sim* s);
/* The world's model (the scenario's actuator armature included); owned by the
 * sim, valid while it lives. Usable with fulcrum_data_new and the algorithms. */
FULCRUM_C_API const fulcrum_model* fulcrum_sim_model(const fulcrum_sim* s);

/* n physics steps (n >= 0) with the scenario's pushes and the registered
 * controller (the scenario's, or none under external control). Returns
 * FULCRUM_DIVERGED on divergence (the whole state stays at the last good
 * step: fulcrum_sim_get_full_state and fulcrum_sim_state_hash give what they
 * gave before the diverged step, contact anchors, held sensors, noise
 * generator, controller state and commands included; the message names the
 * step), FULCRUM_ERROR on a bad argument. A step opened by
 * fulcrum_sim_step1 counts as the first of the n and is finished as
 * fulcrum_sim_step2 does (with the commands as they are). */
FULCRUM_C_API int fulcrum_sim_step(fulcrum_sim* s, long n);
/* The step split for an external controller (World::step1 / step2):
 * step1 computes kinematics and contact of the current state and, when
 * fulcrum_sim_control_due, reads the sensors; then read the sensors, set the
 * commands; step2 applies the actuators and the scenario's pushes, runs the
 * dynamics and integrates (FULCRUM_DIVERGED on divergence). step2 without
 * step1 runs step1 first. The registered controller is not called. */
FULCRUM_C_API int fulcrum_sim_step1(fulcrum_sim* s);
FULCRUM_C_API int fulcrum_sim_step2(fulcrum_sim* s);
/* 1 when the step about to be taken starts with a controller update, 0 if
 * not, -1 on NULL. */
FULCRUM_C_API int fulcrum_sim_control_due(const fulcrum_sim* s);
/* on != 0: detach the scenario's controller (fulcrum_sim_step then holds the
 * commands the embedder sets); on == 0: put it back. */
FULCRUM_C_API int fulcrum_sim_set_external_control(fulcrum_sim* s, int on);

FULCRUM_C_API long fulcrum_sim_step_count(const fulcrum_sim* s);     /* physics steps taken */
FULCRUM_C_API long fulcrum_sim_planned_steps(const fulcrum_sim* s);  /* the scenario's duration in steps */
FULCRUM_C_API double fulcrum_sim_time(const fulcrum_sim* s);         /* simulated time [s] */
FULCRUM_C_API double fulcrum_sim_dt(const fulcrum_sim* s);           /* physics step [s] */
FULCRUM_C_API int fulcrum_sim_control_every(const fulcrum_sim* s);  /* controller period in physics steps */

/* Current q[nq], v[nv] (either may be NULL). */
FULCRUM_C_API int fulcrum_sim_get_state(const fulcrum_sim* s, double* q, double* v);
/* The state hash as text ("0x" + 16 hex digits; size >= FULCRUM_HASH_SIZE):
 * the same text as summary.json's state_hash after the same steps. */
FULCRUM_C_API int fulcrum_sim_state_hash(const fulcrum_sim* s, char* out, size_t size);

/* Flat state (World::stateSize/getState/setState; layout in
 * docs/simulation.md, "Flat state"): size is the caller's array length and
 * must equal fulcrum_sim_state_size. set validates (sizes, finite values, unit
 * quaternion, contact statuses) and leaves the state unchanged on failure; on
 * success it also drops what was pending for the next step (an open step1 and
 * its pushes), so the future depends only on the state set and the inputs
 * given from then on. */
FULCRUM_C_API long fulcrum_sim_state_size(const fulcrum_sim* s);
FULCRUM_C_API int fulcrum_sim_get_full_state(const fulcrum_sim* s, double* out, size_t size);
FULCRUM_C_API int fulcrum_sim_set_full_state(fulcrum_sim* s, const double* in, size_t size);

/* ---- actuators and commands ------------------------------------------------ */

FULCRUM_C_API int fulcrum_sim_nactuators(const fulcrum_sim* s);
/* Name of actuator i: the joint it drives; NULL when out of range. */
FULCRUM_C_API const char* fulcrum_sim_actuator_name(const fulcrum_sim* s, int i);
/* Model joint index (fulcrum_model_joint_*) of actuator i; -1 when out of range. */
FULCRUM_C_API int fulcrum_sim_actuator_joint(const fulcrum_sim* s, int i);
/* FULCRUM_ACTUATOR_* of actuator i; -1 when out of range. */
FULCRUM_C_API int fulcrum_sim_actuator_mode(const fulcrum_sim* s, int i);
/* Sets actuator i's held command (value; rate: qdot_d in position mode, else
 * unused). Fails (nothing changed) on a bad index or a non-finite value. */
FULCRUM_C_API int fulcrum_sim_set_command(fulcrum_sim* s, int i, double value, double rate);
/* Sets every command: values[n], rates[n] (rates may be NULL: 0), n must be
 * fulcrum_sim_nactuators. Nothing changes on failure. */
FULCRUM_C_API int fulcrum_sim_set_commands(fulcrum_sim* s, const double* values, const double* rates, int n);
/* Reads the held commands (either array may be NULL). */
FULCRUM_C_API int fulcrum_sim_get_commands(const fulcrum_sim* s, double* values, double* rates, int n);
/* Joint torques applied by the actuators in the last step, tau[nv]. */
FULCRUM_C_API int fulcrum_sim_joint_torques(const fulcrum_sim* s, double* tau);

/* ---- sensors (held since the last controller update) and contact ---------- */

FULCRUM_C_API int fulcrum_sim_nsoles(const fulcrum_sim* s);
/* Name of sole k (as in the scenario), NULL when out of range. */
FULCRUM_C_API const char* fulcrum_sim_sole_name(const fulcrum_sim* s, int k);
/* Time [s] of the held sensor readings. */
FULCRUM_C_API double fulcrum_sim_sensor_time(const fulcrum_sim* s);
/* Force/torque sensor of sole k: wrench[6] = [n; f] foot -> ground in the
 * sensor frame about its origin, zmp_sole[3] (sole frame, z = 0),
 * zmp_world[3], *normal_force (>= 0 when pushing on the ground), *zmp_valid
 * (1 when the normal force is above the threshold). Any output may be NULL. */
FULCRUM_C_API int fulcrum_sim_ft(const fulcrum_sim* s, int k, double wrench[6], double zmp_sole[3], double zmp_world[3],
                   double* normal_force, int* zmp_valid);
/* IMU on the root link: quat[4] = orientation w x y z (world), gyro[3] =
 * angular velocity in root-link axes. Either may be NULL. */
FULCRUM_C_API int fulcrum_sim_imu(const fulcrum_sim* s, double quat[4], double gyro[3]);
/* Encoders: q[njoints], v[njoints], engine joint order. Either may be NULL. */
FULCRUM_C_API int fulcrum_sim_encoders(const fulcrum_sim* s, double* q, double* v);
/* Contact wrench of sole k from the last evaluation: wrench_world[6] = [n; f]
 * ground -> foot, world axes about the world origin; cop_world[3]; normal
 * force; FULCRUM_CONTACT_* status; points in contact. Any output may be NULL. */
FULCRUM_C_API int fulcrum_sim_sole_wrench(const fulcrum_sim* s, int k, double wrench_world[6], double cop_world[3],
                            double* normal_force, int* status, int* points_in_contact);
/* Collision geometry (robot.collisions: true; docs/contact.md): the number of
 * geometries (-1 on a NULL sim), geometry g's name ("LINK/collision[i]"; NULL
 * when out of range), and its contact with the ground in the last evaluation:
 * *touching_slots, the deepest *depth [m], the ground's total force_world[3] on
 * it. Any output may be NULL. */
FULCRUM_C_API int fulcrum_sim_num_geometries(const fulcrum_sim* s);
FULCRUM_C_API const char* fulcrum_sim_geometry_name(const fulcrum_sim* s, int g);
FULCRUM_C_API int fulcrum_sim_geometry_contact(const fulcrum_sim* s, int g, int* touching_slots, double* depth,
                                               double force_world[3]);

#ifdef __cplusplus
}  /* extern "C" */
#endif

#endif /* FULCRUM_FULCRUM_H */
