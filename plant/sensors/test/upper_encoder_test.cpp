// Upper absolute encoder model: quantisation and noise statistics, zero offset, eccentricity and
// its second harmonic, the mounting misalignment's harmonics (against the exact kinematics they
// come from), latency and jitter, faults, the stability of the random streams, and no allocation.
#include "plant/sensors/upper_encoder.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "tools/testing/allocation_counter.hpp"

namespace zenith::plant {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr std::int64_t kMs = 1'000'000;

// Running mean and standard deviation.
struct Stats {
  double n = 0, sum = 0, sum2 = 0, lo = INFINITY, hi = -INFINITY;
  void add(double x) {
    n += 1;
    sum += x;
    sum2 += x * x;
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  double mean() const { return sum / n; }
  double sigma() const { return std::sqrt(std::max(sum2 / n - mean() * mean(), 0.0)); }
};

// A history filled at 1 kHz from t = 0 to t_end with beta(t) on every leg.
class Trajectory {
 public:
  Trajectory(std::function<double(double)> beta_of_s, std::int64_t t_end_ns) : beta_(beta_of_s) {
    fill_to(t_end_ns);
  }
  // Keeps the history a short way ahead of transmissions, as the physics does.
  void fill_to(std::int64_t t_ns) {
    for (; t_ns_ <= t_ns; t_ns_ += kMs) {
      const double b = beta_(static_cast<double>(t_ns_) * 1e-9);
      history.push(t_ns_, {b, b, b});
    }
  }
  double beta_at(std::int64_t t_ns) const { return beta_(static_cast<double>(t_ns) * 1e-9); }
  JointHistory history;

 private:
  std::function<double(double)> beta_;
  std::int64_t t_ns_ = 0;
};

UpperEncoderParams perfect(int bits = 16) {
  UpperEncoderParams p;
  p.resolution_bits = bits;
  p.noise_sigma_rad = 0.0;
  p.eccentricity_rad = 0.0;
  p.second_harmonic_rad = 0.0;
  p.latency_ns = 0;
  p.latency_jitter_ns = 0;
  return p;
}

// Error of the unbiased estimate (counts + 1/2) LSB against a reference angle, wrapped.
double error_rad(std::uint32_t counts, double lsb, double reference_rad) {
  return std::remainder((counts + 0.5) * lsb - reference_rad, kTwoPi);
}

// Transmits every 10 ms (plus an offset that spreads the phase) and collects f(reading).
template <class F>
void run(UpperEncoder& enc, Trajectory& traj, int count, F&& f, std::int64_t start_ns = 20 * kMs) {
  for (int k = 0; k < count; ++k) {
    const std::int64_t t = start_ns + k * 10 * kMs + (k * 7919) % 1000;
    traj.fill_to(t);
    enc.position_counts(t);
    f(enc.last_reading(), t);
  }
}

TEST(UpperEncoder, QuantisationTruncatesWithTheStatisticsOfAUniformError) {
  // A slow ramp sweeps the sub-count phase uniformly.
  Trajectory traj([](double t) { return 0.3 + 0.0123 * t; }, 0);
  UpperEncoder enc(perfect(), traj.history, 0, 1);
  const double lsb = enc.lsb_rad();
  Stats s;
  run(enc, traj, 20000,
      [&](const EncoderReading& r, std::int64_t) { s.add(r.counts * lsb - r.true_rad); });
  EXPECT_NEAR(s.mean(), -0.5 * lsb, 0.02 * lsb);
  EXPECT_NEAR(s.sigma(), lsb / std::sqrt(12.0), 0.02 * lsb);
  EXPECT_GT(s.lo, -lsb - 1e-12);
  EXPECT_LE(s.hi, 1e-12);
}

TEST(UpperEncoder, NoiseAddsItsSigmaAndNoBias) {
  Trajectory traj([](double t) { return 0.6 + 0.0071 * t; }, 0);
  UpperEncoderParams p = perfect();
  const double lsb = kTwoPi / 65536;
  p.noise_sigma_rad = 3.0 * lsb;
  UpperEncoder enc(p, traj.history, 1, 2);
  Stats s;
  run(enc, traj, 40000,
      [&](const EncoderReading& r, std::int64_t) { s.add(error_rad(r.counts, lsb, r.true_rad)); });
  EXPECT_NEAR(s.mean(), 0.0, 0.03 * lsb);
  const double expected_sigma = std::sqrt(9.0 + 1.0 / 12.0) * lsb;
  EXPECT_NEAR(s.sigma(), expected_sigma, 0.02 * expected_sigma);
}

TEST(UpperEncoder, ZeroOffsetShiftsTheMean) {
  Trajectory traj([](double t) { return 0.5 + 0.0091 * t; }, 0);
  UpperEncoderParams p = perfect();
  p.zero_offset_rad = -0.01;
  UpperEncoder enc(p, traj.history, 2, 3);
  Stats s;
  run(enc, traj, 5000, [&](const EncoderReading& r, std::int64_t) {
    s.add(error_rad(r.counts, enc.lsb_rad(), r.true_rad));
  });
  EXPECT_NEAR(s.mean(), -0.01, 0.05 * enc.lsb_rad());
}

// Least squares of the error against sin, cos of beta and of 2 beta: the two harmonics as
// (amplitude, phase) of a sin(n beta + phase), and the rms of what they leave.
struct Harmonics {
  double amplitude[2], phase[2], residual_rms;
};

Harmonics fit_harmonics(const std::vector<double>& beta, const std::vector<double>& error) {
  Eigen::Matrix4d normal = Eigen::Matrix4d::Zero();
  Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
  const auto basis = [](double b) {
    return Eigen::Vector4d(std::sin(b), std::cos(b), std::sin(2 * b), std::cos(2 * b));
  };
  for (std::size_t k = 0; k < beta.size(); ++k) {
    const Eigen::Vector4d x = basis(beta[k]);
    normal += x * x.transpose();
    rhs += error[k] * x;
  }
  const Eigen::Vector4d c = normal.ldlt().solve(rhs);
  double sum2 = 0.0;
  for (std::size_t k = 0; k < beta.size(); ++k) {
    const double r = error[k] - c.dot(basis(beta[k]));
    sum2 += r * r;
  }
  // a sin(n b + phi) = a cos(phi) sin(n b) + a sin(phi) cos(n b)
  return {{std::hypot(c[0], c[1]), std::hypot(c[2], c[3])},
          {std::atan2(c[1], c[0]), std::atan2(c[3], c[2])},
          std::sqrt(sum2 / static_cast<double>(beta.size()))};
}

// Two full revolutions at 19 bits, so that quantisation is small against the errors.
Harmonics measured_harmonics(const UpperEncoderParams& p, double* formula_rms = nullptr) {
  Trajectory traj([](double t) { return -3.0 + 0.06 * t; }, 0);
  UpperEncoder enc(p, traj.history, 0, 4);
  std::vector<double> beta, error;
  double sum2 = 0.0;
  run(enc, traj, 21000, [&](const EncoderReading& r, std::int64_t) {
    beta.push_back(r.true_rad);
    error.push_back(error_rad(r.counts, enc.lsb_rad(), r.true_rad));
    // The documented formula, written out here.
    const double expected =
        p.eccentricity_rad * std::sin(r.true_rad + p.eccentricity_phase_rad) +
        p.second_harmonic_rad * std::sin(2 * r.true_rad + p.second_harmonic_phase_rad) +
        p.mounting_offset_m / p.coupling_radius_m *
            std::sin(r.true_rad + p.mounting_offset_phase_rad) +
        0.25 * p.mounting_tilt_rad * p.mounting_tilt_rad *
            std::sin(2 * (r.true_rad + p.mounting_tilt_phase_rad));
    const double d = error.back() - expected;
    sum2 += d * d;
  });
  if (formula_rms != nullptr) *formula_rms = std::sqrt(sum2 / static_cast<double>(beta.size()));
  return fit_harmonics(beta, error);
}

TEST(UpperEncoder, EccentricityAndItsSecondHarmonicFollowTheirFormula) {
  UpperEncoderParams p = perfect(19);
  p.eccentricity_rad = 1e-3;
  p.eccentricity_phase_rad = 0.7;
  p.second_harmonic_rad = 4e-4;
  p.second_harmonic_phase_rad = -1.2;
  double formula_rms = 0.0;
  const Harmonics h = measured_harmonics(p, &formula_rms);
  EXPECT_NEAR(h.amplitude[0], 1e-3, 1e-5);
  EXPECT_NEAR(h.phase[0], 0.7, 0.01);
  EXPECT_NEAR(h.amplitude[1], 4e-4, 4e-6);
  EXPECT_NEAR(h.phase[1], -1.2, 0.01);
  // e1 sin(beta + phi1) + e2 sin(2 beta + phi2) leaves the quantisation only (LSB / sqrt 12).
  const double lsb = kTwoPi / (1 << 19);
  EXPECT_LT(formula_rms, 0.35 * lsb);
  EXPECT_LT(h.residual_rms, 0.35 * lsb);
}

TEST(UpperEncoder, MountingMisalignmentGivesItsOnceAndTwicePerRevolutionErrors) {
  UpperEncoderParams p = perfect(19);
  p.mounting_offset_m = 3e-5;  // 1e-3 rad at the 30 mm coupling radius
  p.mounting_offset_phase_rad = 0.4;
  p.mounting_tilt_rad = 0.05;  // 6.25e-4 rad twice per revolution
  p.mounting_tilt_phase_rad = 0.3;
  ASSERT_EQ(p.coupling_radius_m, 0.03);
  double formula_rms = 0.0;
  const Harmonics h = measured_harmonics(p, &formula_rms);
  EXPECT_NEAR(h.amplitude[0], 1e-3, 1e-5);
  EXPECT_NEAR(h.phase[0], 0.4, 0.01);
  EXPECT_NEAR(h.amplitude[1], 6.25e-4, 6e-6);
  EXPECT_NEAR(h.phase[1], 0.6, 0.01);  // 2 x the tilt's direction
  EXPECT_LT(formula_rms, 0.35 * kTwoPi / (1 << 19));
  // Both add to the encoder's own harmonics.
  p.eccentricity_rad = 1e-3;
  p.eccentricity_phase_rad = 0.4;
  EXPECT_NEAR(measured_harmonics(p).amplitude[0], 2e-3, 2e-5);
}

// The model's amplitudes are the first order of the exact kinematics they stand for.
TEST(UpperEncoder, MisalignmentAmplitudesAreTheFirstOrderOfTheExactKinematics) {
  std::vector<double> beta, radial, hooke;
  const double r = 0.03, offset = 3e-5, phi = 0.4, tilt = 0.05;
  for (int k = 0; k < 3600; ++k) {
    const double b = -std::numbers::pi + kTwoPi * k / 3600.0;
    beta.push_back(b);
    // A driver at radius r on the joint, seen from the encoder's axis, which sits `offset` from
    // the joint's towards the direction -phi: the encoder leads by (offset / r) sin(beta + phi).
    const double x = r * std::cos(b) - offset * std::cos(-phi);
    const double y = r * std::sin(b) - offset * std::sin(-phi);
    radial.push_back(std::remainder(std::atan2(y, x) - b, kTwoPi));
    // Hooke's joint: tan(out) = tan(in) / cos(tilt), angles from the plane of the tilt.
    const double out = std::atan2(std::sin(b) / std::cos(tilt), std::cos(b));
    hooke.push_back(std::remainder(out - b, kTwoPi));
  }
  const Harmonics hr = fit_harmonics(beta, radial);
  EXPECT_NEAR(hr.amplitude[0], offset / r, 1e-3 * offset / r);
  EXPECT_NEAR(hr.phase[0], phi, 1e-3);
  EXPECT_LT(hr.amplitude[1], 1e-3 * offset / r);  // (offset / r)^2 / 2
  const Harmonics hh = fit_harmonics(beta, hooke);
  EXPECT_NEAR(hh.amplitude[1], tilt * tilt / 4, 1e-3 * tilt * tilt / 4);
  EXPECT_NEAR(hh.phase[1], 0.0, 1e-6);
  EXPECT_LT(hh.amplitude[0], 1e-9);
}

// Implied latency from a fast ramp: the transmitted angle is beta(t - latency).
struct LatencyFixture {
  static constexpr double kRate_rad_s = 2.0;
  Trajectory traj{[](double t) { return kRate_rad_s * t; }, 0};
  double implied_latency_ns(const EncoderReading& r, std::int64_t t, double lsb) const {
    return -std::remainder((r.counts + 0.5) * lsb - traj.beta_at(t), kTwoPi) / kRate_rad_s * 1e9;
  }
};

TEST(UpperEncoder, LatencyAndJitterAppearAsConfigured) {
  LatencyFixture f;
  UpperEncoderParams p = perfect(19);
  p.latency_ns = 2 * kMs;
  p.latency_jitter_ns = kMs / 2;
  UpperEncoder enc(p, f.traj.history, 0, 5);
  const double quantum_ns = enc.lsb_rad() / LatencyFixture::kRate_rad_s * 1e9;  // ~6 us
  Stats s;
  run(enc, f.traj, 6000, [&](const EncoderReading& r, std::int64_t t) {
    s.add(f.implied_latency_ns(r, t, enc.lsb_rad()));
  });
  EXPECT_NEAR(s.mean(), 2e6, 0.02e6);
  EXPECT_NEAR(s.sigma(), 0.5e6 / std::sqrt(3.0), 0.02e6);  // uniform +-0.5 ms
  EXPECT_GT(s.lo, 1.5e6 - quantum_ns);
  EXPECT_LT(s.hi, 2.5e6 + quantum_ns);
}

TEST(UpperEncoder, AddedLatencyFaultDelaysTheSample) {
  LatencyFixture f;
  UpperEncoderParams p = perfect(19);
  p.latency_ns = kMs;
  UpperEncoder enc(p, f.traj.history, 0, 6);
  enc.set_faults({.added_latency_ns = 3 * kMs});
  Stats s;
  run(enc, f.traj, 500, [&](const EncoderReading& r, std::int64_t t) {
    s.add(f.implied_latency_ns(r, t, enc.lsb_rad()));
  });
  EXPECT_NEAR(s.mean(), 4e6, 0.01e6);
}

TEST(UpperEncoder, StuckRepeatsTheLastValueThenRecovers) {
  Trajectory traj([](double t) { return 0.2 + 0.1 * t; }, 0);
  UpperEncoder enc(perfect(), traj.history, 0, 7);
  traj.fill_to(100 * kMs);
  const std::uint32_t before = enc.position_counts(100 * kMs);
  enc.set_faults({.stuck = true});
  for (std::int64_t t = 110 * kMs; t < 400 * kMs; t += 10 * kMs) {
    traj.fill_to(t);
    EXPECT_EQ(enc.position_counts(t), before);
    EXPECT_TRUE(enc.last_reading().stuck);
  }
  enc.set_faults({});
  traj.fill_to(400 * kMs);
  const std::uint32_t after = enc.position_counts(400 * kMs);
  EXPECT_EQ(after, single_turn_counts(0.2 + 0.1 * 0.4, enc.counts_per_rev()));
  EXPECT_FALSE(enc.last_reading().stuck);
}

TEST(UpperEncoder, NoiseBurstAndJumpFaults) {
  Trajectory traj([](double t) { return 0.4 + 0.0047 * t; }, 0);
  UpperEncoder enc(perfect(), traj.history, 0, 8);
  const double lsb = enc.lsb_rad();
  Stats burst;
  enc.set_faults({.extra_noise_sigma_rad = 10.0 * lsb});
  run(enc, traj, 10000, [&](const EncoderReading& r, std::int64_t) {
    burst.add(error_rad(r.counts, lsb, r.true_rad));
  });
  EXPECT_NEAR(burst.sigma(), std::sqrt(100.0 + 1.0 / 12.0) * lsb, 0.3 * lsb);
  Stats jump;
  enc.set_faults({.jump_rad = 0.05});
  run(
      enc, traj, 2000,
      [&](const EncoderReading& r, std::int64_t) {
        jump.add(error_rad(r.counts, lsb, r.true_rad));
      },
      200'000 * kMs);
  EXPECT_NEAR(jump.mean(), 0.05, 0.05 * lsb);
}

TEST(UpperEncoder, AFaultDoesNotShiftTheRandomStreamsOfTheRestOfTheRun) {
  Trajectory traj([](double t) { return 0.5 + 0.01 * t; }, 0);
  UpperEncoderParams p;  // defaults: noise, jitter
  UpperEncoder clean(p, traj.history, 0, 9);
  UpperEncoder faulty(p, traj.history, 0, 9);
  int compared = 0;
  for (int k = 0; k < 300; ++k) {
    const std::int64_t t = 20 * kMs + k * 10 * kMs;
    traj.fill_to(t);
    if (k == 100) faulty.set_faults({.stuck = true, .extra_noise_sigma_rad = 1e-3});
    if (k == 150) faulty.set_faults({});
    const std::uint32_t a = clean.position_counts(t);
    const std::uint32_t b = faulty.position_counts(t);
    if (k < 100 || k >= 150) {
      EXPECT_EQ(a, b) << k;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 250);
}

TEST(UpperEncoder, CountsAreSingleTurnAndWrap) {
  EXPECT_EQ(single_turn_counts(0.0, 65536), 0u);
  EXPECT_EQ(single_turn_counts(-1e-9, 65536), 65535u);
  EXPECT_EQ(single_turn_counts(kTwoPi + 1e-9, 65536), 0u);
  EXPECT_EQ(single_turn_counts(std::numbers::pi, 65536), 32768u);
  EXPECT_EQ(single_turn_counts(-1e-300, 65536), 0u);  // rounds to a full turn: wraps to 0
}

TEST(UpperEncoder, RejectsOutOfRangeParameters) {
  const JointHistory h;
  UpperEncoderParams p;
  p.resolution_bits = 11;
  EXPECT_THROW(UpperEncoder(p, h, 0, 1), std::invalid_argument);
  p.resolution_bits = 20;
  EXPECT_THROW(UpperEncoder(p, h, 0, 1), std::invalid_argument);
  p = {};
  p.noise_sigma_rad = -1.0;
  EXPECT_THROW(UpperEncoder(p, h, 0, 1), std::invalid_argument);
  EXPECT_THROW(UpperEncoder(UpperEncoderParams{}, h, 3, 1), std::invalid_argument);
  for (int bits = 12; bits <= 19; ++bits) {
    p = {};
    p.resolution_bits = bits;
    EXPECT_EQ(UpperEncoder(p, h, 0, 1).counts_per_rev(), 1u << bits);
  }
}

TEST(UpperEncoder, TransmittingNeverAllocates) {
  Trajectory traj([](double t) { return 0.5 + 0.01 * t; }, 1000 * kMs);
  UpperEncoder enc(UpperEncoderParams{}, traj.history, 0, 10);
  enc.set_faults({.extra_noise_sigma_rad = 1e-4, .jump_rad = 1e-3, .added_latency_ns = 100});
  const long before = zenith::testing::allocation_count();
  std::uint32_t sum = 0;
  for (std::int64_t t = 0; t < 1000 * kMs; t += 10 * kMs) sum += enc.position_counts(t);
  EXPECT_EQ(zenith::testing::allocation_count(), before);
  EXPECT_GT(sum, 0u);
}

}  // namespace
}  // namespace zenith::plant
