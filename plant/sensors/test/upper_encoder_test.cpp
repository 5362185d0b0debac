// Upper absolute encoder model: quantisation and noise statistics, zero offset, eccentricity,
// latency and jitter, faults, the stability of the random streams, and no allocation.
#include "plant/sensors/upper_encoder.hpp"

#include <gtest/gtest.h>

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

TEST(UpperEncoder, EccentricityIsOncePerRevolutionWithItsAmplitudeAndPhase) {
  // Two full revolutions; 19 bits so that quantisation is small against the 1 mrad error.
  Trajectory traj([](double t) { return -3.0 + 0.06 * t; }, 0);
  UpperEncoderParams p = perfect(19);
  p.eccentricity_rad = 1e-3;
  p.eccentricity_phase_rad = 0.7;
  UpperEncoder enc(p, traj.history, 0, 4);
  // Least squares of error = a sin(beta) + b cos(beta).
  double ss = 0, sc = 0, cc = 0, es = 0, ec = 0;
  run(enc, traj, 21000, [&](const EncoderReading& r, std::int64_t) {
    const double e = error_rad(r.counts, enc.lsb_rad(), r.true_rad);
    const double s = std::sin(r.true_rad);
    const double c = std::cos(r.true_rad);
    ss += s * s;
    sc += s * c;
    cc += c * c;
    es += e * s;
    ec += e * c;
  });
  const double det = ss * cc - sc * sc;
  const double a = (es * cc - ec * sc) / det;
  const double b = (ec * ss - es * sc) / det;
  EXPECT_NEAR(std::hypot(a, b), 1e-3, 1e-5);
  EXPECT_NEAR(std::atan2(b, a), 0.7, 0.01);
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
