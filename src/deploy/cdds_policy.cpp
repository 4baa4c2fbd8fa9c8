// The C API over cdds::deploy::Policy. No exception crosses the C boundary.
#include "cdds/deploy/cdds_policy.h"

#include <cstring>
#include <exception>
#include <new>
#include <string>
#include <utility>

#include "cdds/deploy/policy.hpp"

struct cdds_policy {
  explicit cdds_policy(cdds::deploy::Policy p) : policy(std::move(p)) {}
  cdds::deploy::Policy policy;
};

namespace {

void write_error(char* err, size_t err_len, const std::string& message) {
  if (err == nullptr || err_len == 0) return;
  const size_t n = std::min(message.size(), err_len - 1);
  std::memcpy(err, message.data(), n);
  err[n] = '\0';
}

}  // namespace

extern "C" {

cdds_policy* cdds_policy_load(const char* path, char* err, size_t err_len) {
  return cdds_policy_load_flags(path, 0, err, err_len);
}

cdds_policy* cdds_policy_load_flags(const char* path, unsigned flags, char* err, size_t err_len) {
  if (path == nullptr) {
    write_error(err, err_len, "cdds_policy_load: path is NULL");
    return nullptr;
  }
  if ((flags & ~CDDS_POLICY_REQUIRE_DIGEST) != 0) {
    write_error(err, err_len, std::string(path) + ": cdds_policy_load_flags: unknown flags " +
                                  std::to_string(flags & ~CDDS_POLICY_REQUIRE_DIGEST));
    return nullptr;
  }
  try {
    cdds::deploy::LoadOptions options;
    options.require_digest = (flags & CDDS_POLICY_REQUIRE_DIGEST) != 0;
    cdds_policy* p = new cdds_policy(cdds::deploy::Policy::load(path, options));
    write_error(err, err_len, "");
    return p;
  } catch (const std::exception& e) {
    // cdds's messages name the file; anything else (std::bad_alloc) is given it here.
    const std::string what = e.what();
    write_error(err, err_len, what.rfind(path, 0) == 0 ? what : std::string(path) + ": " + what);
  } catch (...) {
    write_error(err, err_len, std::string(path) + ": unknown error while loading");
  }
  return nullptr;
}

int cdds_policy_act(cdds_policy* policy, const float* bins_or_scan, int n, float v_user,
                    float omega_user, float v_chair, float omega_chair, float* v_ref,
                    float* omega_ref) {
  if (policy == nullptr || bins_or_scan == nullptr || v_ref == nullptr || omega_ref == nullptr) {
    return -1;
  }
  cdds::deploy::Policy& p = policy->policy;
  cdds::deploy::Command c;
  const bool guarded = p.meta().guard.horizon > 0;  // the guard needs the raw scan
  if (n == p.meta().lidar_beams) {
    c = p.act_scan(bins_or_scan, n, v_user, omega_user, v_chair, omega_chair);
  } else if (n == p.meta().lidar_bins && !guarded) {
    c = p.act_bins(bins_or_scan, v_user, omega_user, v_chair, omega_chair);
  } else {
    return -1;
  }
  *v_ref = static_cast<float>(c.v_ref);
  *omega_ref = static_cast<float>(c.omega_ref);
  return 0;
}

void cdds_policy_reset(cdds_policy* policy) {
  if (policy != nullptr) policy->policy.reset();
}

void cdds_policy_set_scan_age(cdds_policy* policy, float seconds) {
  if (policy != nullptr) policy->policy.set_scan_age(seconds);
}

int cdds_policy_lidar_bins(const cdds_policy* policy) {
  return policy != nullptr ? policy->policy.meta().lidar_bins : 0;
}

int cdds_policy_lidar_beams(const cdds_policy* policy) {
  return policy != nullptr ? policy->policy.meta().lidar_beams : 0;
}

float cdds_policy_v_max(const cdds_policy* policy) {
  return policy != nullptr ? static_cast<float>(policy->policy.meta().v_max) : 0.0f;
}

float cdds_policy_omega_max(const cdds_policy* policy) {
  return policy != nullptr ? static_cast<float>(policy->policy.meta().omega_max) : 0.0f;
}

int cdds_policy_digest_verified(const cdds_policy* policy) {
  return policy != nullptr && !policy->policy.model().file_sha256.empty() ? 1 : 0;
}

void cdds_policy_free(cdds_policy* policy) { delete policy; }

}  // extern "C"
