// Wind: mean and variance as configured, the spectrum's Davenport-like shape (a statistical test
// with a fixed seed), the 1 - cos gust, the drag force, determinism.
#include "plant/physics/wind_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

namespace zenith::plant {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr std::int64_t kMs = 1'000'000;

// In-place radix-2 FFT (size a power of two).
void fft(std::vector<std::complex<double>>& a) {
  const std::size_t n = a.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const std::complex<double> w = std::polar(1.0, -2.0 * kPi / static_cast<double>(len));
    for (std::size_t i = 0; i < n; i += len) {
      std::complex<double> wk = 1.0;
      for (std::size_t k = 0; k < len / 2; ++k) {
        const std::complex<double> u = a[i + k], v = a[i + k + len / 2] * wk;
        a[i + k] = u + v;
        a[i + k + len / 2] = u - v;
        wk *= w;
      }
    }
  }
}

// A turbulent record, decimated to 10 Hz by 100-sample means.
struct Record {
  double mean = 0.0, variance = 0.0;
  std::vector<double> decimated;
};

Record simulate(const WindParams& p, double seconds, std::uint64_t seed) {
  WindModel wind(p, kMs, seed);
  Record r;
  const auto n = static_cast<long>(seconds * 1000.0);
  double sum = 0.0, sum2 = 0.0, block = 0.0;
  for (long k = 0; k < n; ++k) {
    const double v = wind.step(k * kMs);
    sum += v;
    sum2 += v * v;
    block += v;
    if (k % 100 == 99) {
      r.decimated.push_back(block / 100.0);
      block = 0.0;
    }
  }
  r.mean = sum / static_cast<double>(n);
  r.variance = sum2 / static_cast<double>(n) - r.mean * r.mean;
  return r;
}

// A short length scale so that a two-hour record holds hundreds of gust lengths (L / U = 12 s).
WindParams test_wind() {
  WindParams p;
  p.mean_speed_m_s = 10.0;
  p.surface_drag_coefficient = 0.005;
  p.length_scale_m = 120.0;
  return p;
}

TEST(WindModel, MeanAndVarianceAreAsConfigured) {
  const WindParams p = test_wind();
  const Record r = simulate(p, 7200.0, 11);
  const double sigma2 = 6.0 * p.surface_drag_coefficient * p.mean_speed_m_s * p.mean_speed_m_s;
  EXPECT_NEAR(r.mean, p.mean_speed_m_s, 0.02 * p.mean_speed_m_s);
  EXPECT_NEAR(r.variance, sigma2, 0.05 * sigma2);
  EXPECT_DOUBLE_EQ(WindModel(p, kMs, 1).turbulence_sigma_m_s(), std::sqrt(sigma2));
}

TEST(WindModel, SpectrumFollowsDavenportBandByBand) {
  const WindParams p = test_wind();
  const Record r = simulate(p, 7200.0, 12);
  // Welch: Hann-windowed segments of 4096 samples at 10 Hz (409.6 s), half overlapping.
  constexpr std::size_t kSeg = 4096;
  constexpr double kFs = 10.0;
  std::vector<double> psd(kSeg / 2, 0.0);
  double window_power = 0.0;
  for (std::size_t k = 0; k < kSeg; ++k) {
    const double w = 0.5 - 0.5 * std::cos(2.0 * kPi * static_cast<double>(k) / kSeg);
    window_power += w * w;
  }
  int segments = 0;
  for (std::size_t start = 0; start + kSeg <= r.decimated.size(); start += kSeg / 2) {
    std::vector<std::complex<double>> x(kSeg);
    for (std::size_t k = 0; k < kSeg; ++k) {
      const double w = 0.5 - 0.5 * std::cos(2.0 * kPi * static_cast<double>(k) / kSeg);
      x[k] = w * (r.decimated[start + k] - r.mean);
    }
    fft(x);
    for (std::size_t k = 1; k < kSeg / 2; ++k)
      psd[k] += 2.0 * std::norm(x[k]) / (kFs * window_power);
    ++segments;
  }
  ASSERT_GE(segments, 30);
  // Octave bands from 0.02 Hz (x = 0.24) to 2.56 Hz (x = 31), power against Davenport's,
  // corrected for the 100-sample means (|sinc(f / 10 Hz)|^2).
  const double df = kFs / kSeg;
  for (double lo = 0.02; lo < 2.0; lo *= 2.0) {
    double measured = 0.0, expected = 0.0;
    for (std::size_t k = 1; k < kSeg / 2; ++k) {
      const double f = static_cast<double>(k) * df;
      if (f < lo || f >= 2.0 * lo) continue;
      const double sinc = std::sin(kPi * f / kFs) / (kPi * f / kFs);
      measured += psd[k] / segments / (sinc * sinc) * df;
      expected +=
          davenport_psd(f, p.mean_speed_m_s, p.surface_drag_coefficient, p.length_scale_m) * df;
    }
    EXPECT_NEAR(measured / expected, 1.0, 0.15) << "band " << lo << ".." << 2 * lo << " Hz";
  }
}

TEST(WindModel, DavenportPsdIntegratesToSixKappaUSquared) {
  // Numerical integral of the reference formula on a log grid (checks davenport_psd itself).
  const double u = 7.0, kappa = 0.004, l = 1200.0;
  double integral = 0.0;
  for (double lf = -8.0; lf < 6.0; lf += 1e-4) {
    const double f = std::pow(10.0, lf + 0.5e-4);
    integral += davenport_psd(f, u, kappa, l) * f * std::log(10.0) * 1e-4;
  }
  EXPECT_NEAR(integral, 6.0 * kappa * u * u, 1e-3 * 6.0 * kappa * u * u);
}

TEST(WindModel, GustHasTheOneMinusCosineShape) {
  WindParams p;
  p.mean_speed_m_s = 4.0;
  p.surface_drag_coefficient = 0.0;  // no turbulence: the gust alone
  WindModel wind(p, kMs, 1);
  wind.set_gust({6.0, 1000 * kMs, 2000 * kMs});
  EXPECT_DOUBLE_EQ(wind.step(999 * kMs), 4.0);
  EXPECT_NEAR(wind.step(1500 * kMs), 4.0 + 3.0, 1e-12);  // a quarter in: A/2
  EXPECT_NEAR(wind.step(2000 * kMs), 4.0 + 6.0, 1e-12);  // the middle: A
  EXPECT_NEAR(wind.step(3000 * kMs), 4.0, 1e-12);        // the end
  EXPECT_DOUBLE_EQ(wind.step(3001 * kMs), 4.0);
  EXPECT_DOUBLE_EQ(wind.gust_m_s(), 0.0);
}

TEST(WindModel, DragForceIsAlongTheWindAndQuadraticInSpeed) {
  WindParams p;
  p.mean_speed_m_s = 10.0;
  p.surface_drag_coefficient = 0.0;
  p.direction_rad = kPi / 2;
  WindModel wind(p, kMs, 1);
  wind.step(0);
  const double expected = 0.5 * p.air_density_kg_m3 * p.force_coefficient * p.area_m2 * 100.0;
  EXPECT_NEAR(wind.force_N().y(), expected, 1e-9);
  EXPECT_NEAR(wind.force_N().x(), 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(wind.force_N().z(), 0.0);
}

TEST(WindModel, NoWindIsCalm) {
  WindParams p;
  p.mean_speed_m_s = 0.0;
  WindModel wind(p, kMs, 3);
  for (int k = 0; k < 1000; ++k) EXPECT_EQ(wind.step(k * kMs), 0.0);
  EXPECT_EQ(wind.force_N().norm(), 0.0);
}

TEST(WindModel, SameSeedSameWindDifferentSeedDifferentWind) {
  WindModel a(WindParams{}, kMs, 5), b(WindParams{}, kMs, 5), c(WindParams{}, kMs, 6);
  int differ = 0;
  for (int k = 0; k < 5000; ++k) {
    const double va = a.step(k * kMs);
    EXPECT_EQ(va, b.step(k * kMs));
    differ += va != c.step(k * kMs);
  }
  EXPECT_GT(differ, 4990);
}

TEST(WindModel, RejectsOutOfRangeParameters) {
  WindParams p;
  p.mean_speed_m_s = -1.0;
  EXPECT_THROW(WindModel(p, kMs, 1), std::invalid_argument);
  p = {};
  p.length_scale_m = 0.0;
  EXPECT_THROW(WindModel(p, kMs, 1), std::invalid_argument);
}

}  // namespace
}  // namespace zenith::plant
