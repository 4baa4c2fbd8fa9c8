/* cdds_policy: run an exported cdds actor (actor.h5) from C (firmware, ROS nodes).
 *
 *   char err[256];
 *   cdds_policy* p = cdds_policy_load("actor.h5", err, sizeof err);
 *   if (!p) { fprintf(stderr, "%s\n", err); return 1; }
 *   float v_ref, omega_ref;
 *   if (cdds_policy_act(p, scan, 360, v_user, omega_user, v_chair, omega_chair,
 *                       &v_ref, &omega_ref) != 0) { ... }
 *   cdds_policy_free(p);
 *
 * Units: ranges in metres, speeds in m/s and rad/s (positive omega = turning left). A handle is
 * used by one thread at a time; cdds_policy_act allocates nothing. Link with cdds_policy (C++,
 * Eigen, HDF5). See docs/formats.md for the file format and the observation contract. */
#ifndef CDDS_DEPLOY_CDDS_POLICY_H
#define CDDS_DEPLOY_CDDS_POLICY_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cdds_policy cdds_policy;

/* Loads and validates an actor.h5. Returns NULL on failure and writes a one-line,
 * NUL-terminated message into err (truncated to err_len bytes; err may be NULL). The file's
 * whole-file digest (docs/formats.md, "File digest") is checked first, with plain reads: a file
 * that does not match it is refused before HDF5 reads any of it. A file without a digest
 * (written before them) loads, with a warning line on stderr. */
cdds_policy* cdds_policy_load(const char* path, char* err, size_t err_len);

/* Flags of cdds_policy_load_flags. */
#define CDDS_POLICY_REQUIRE_DIGEST 1u /* refuse a file without a digest, before HDF5 reads it */

/* cdds_policy_load with flags (0 or CDDS_POLICY_REQUIRE_DIGEST); an unknown flag bit is
 * refused (NULL and a message). */
cdds_policy* cdds_policy_load_flags(const char* path, unsigned flags, char* err, size_t err_len);

/* 1 if the handle's file carried a whole-file digest that matched, 0 if it had none (or the
 * handle is NULL). */
int cdds_policy_digest_verified(const cdds_policy* policy);

/* One control step, called once per control period. bins_or_scan holds n floats: either the
 * lidar_bins bin minima (n == lidar_bins) or a raw scan (n == lidar_beams), beam 0 on the right.
 * Applies the actor (with the lagged bins of earlier calls when the file has meta/obs_history),
 * then the output filter, the authority arbitration and the footprint guard stored in the
 * file. Writes the speed references (m/s, rad/s) and returns 0; returns -1 (and writes nothing)
 * if an argument is NULL or n matches neither count. A file with a guard (meta/guard_horizon >
 * 0) takes raw scans only (it remembers the scan's points): bins return -1. v_chair and
 * omega_chair are the measured speeds; the guard's odometry integrates them. With a back-up
 * (meta/guard_backup_after > 0) *v_ref may be negative, down to -meta/guard_backup_speed: the
 * guard backs the chair out of a trap while the user pushes forward, steered by omega_user.
 * Speeds that are not finite or beyond 100 (m/s, rad/s) in magnitude give a stop, 0 and 0
 * (returning 0), and the call changes no state. */
int cdds_policy_act(cdds_policy* policy, const float* bins_or_scan, int n, float v_user,
                    float omega_user, float v_chair, float omega_chair, float* v_ref,
                    float* omega_ref);

/* Forgets the output filter's state, the observation history and the guard's memory (start of
 * a new run). */
void cdds_policy_reset(cdds_policy* policy);

/* The age in seconds (now minus the scan's time stamp) of the scans the next cdds_policy_act
 * calls get: the guard places their returns where its odometry had the chair then. A negative
 * age goes back to the file's meta/guard_scan_latency (control periods). */
void cdds_policy_set_scan_age(cdds_policy* policy, float seconds);

/* The counts cdds_policy_act accepts for n, and the speed limits (m/s, rad/s). */
int cdds_policy_lidar_bins(const cdds_policy* policy);
int cdds_policy_lidar_beams(const cdds_policy* policy);
float cdds_policy_v_max(const cdds_policy* policy);
float cdds_policy_omega_max(const cdds_policy* policy);

/* Releases a handle; NULL is allowed. */
void cdds_policy_free(cdds_policy* policy);

#ifdef __cplusplus
}
#endif

#endif /* CDDS_DEPLOY_CDDS_POLICY_H */
