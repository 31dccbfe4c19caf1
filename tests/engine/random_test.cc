#include "engine/random.h"

#include <doctest/doctest.h>

#include <cmath>
#include <set>
#include <vector>

namespace cfswarm {
namespace {

TEST_CASE("SplitMix64 matches the published reference sequence for seed 0") {
  // Vigna's splitmix64.c with state 0: the first outputs are these (state advances by the golden
  // gamma each call, and SplitMix64(x) adds the gamma itself).
  CHECK(SplitMix64(0) == 0xE220A8397B1DCDAFull);
  CHECK(SplitMix64(0x9E3779B97F4A7C15ull) == 0x6E789E6AA1B965F4ull);
  CHECK(SplitMix64(2 * 0x9E3779B97F4A7C15ull) == 0x06C45D188009454Full);
}

TEST_CASE(
    "Rng: the same seed gives the same sequence, another seed another, copies share a future") {
  Rng a(1234), b(1234), c(1235);
  int equal_to_c = 0;
  for (int i = 0; i < 1000; ++i) {
    const std::uint64_t x = a.NextU64();
    REQUIRE(x == b.NextU64());
    equal_to_c += x == c.NextU64() ? 1 : 0;
  }
  CHECK(equal_to_c == 0);
  Rng n1(99), n2(99);
  for (int i = 0; i < 1001; ++i) REQUIRE(n1.Normal() == n2.Normal());
  // An odd number of Normal() calls leaves a spare; a copy must replay it too.
  Rng copy = n1;
  for (int i = 0; i < 10; ++i) REQUIRE(copy.Normal() == n1.Normal());
}

TEST_CASE("StreamSeed differs for different run seeds, vehicle keys and stream ids") {
  const std::uint64_t run = 42;
  std::set<std::uint64_t> seeds;
  const char* ids[] = {"cf1", "cf2", "cf10", "cf01", ""};
  const Stream streams[] = {Stream::kImuGyro, Stream::kImuAccel, Stream::kOdometry};
  for (const char* id : ids) {
    for (Stream s : streams) {
      for (std::uint64_t r : {run, run + 1}) {
        seeds.insert(StreamSeed(r, HashId(id), static_cast<std::uint64_t>(s)));
      }
    }
  }
  CHECK(seeds.size() == 5 * 3 * 2);
  // Vehicle keys from ids: distinct ids, distinct keys; the same id, the same key.
  CHECK(HashId("cf1") != HashId("cf2"));
  CHECK(HashId("cf1") == HashId(std::string_view("xcf1").substr(1)));
  // FNV-1a 64 reference values: the empty string is the offset basis; "a" is 0xaf63dc4c8601ec8c.
  CHECK(HashId("") == 0xCBF29CE484222325ull);
  CHECK(HashId("a") == 0xAF63DC4C8601EC8Cull);
}

TEST_CASE("Rng::Normal has mean 0, standard deviation 1 and a Gaussian shape over 200k samples") {
  Rng rng(StreamSeed(7, HashId("cf1"), static_cast<std::uint64_t>(Stream::kImuGyro)));
  const int n = 200000;
  double sum = 0, sum2 = 0, sum3 = 0, sum4 = 0;
  int within_one_sigma = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.Normal();
    REQUIRE(std::isfinite(x));
    sum += x;
    sum2 += x * x;
    sum3 += x * x * x;
    sum4 += x * x * x * x;
    within_one_sigma += std::abs(x) < 1.0 ? 1 : 0;
  }
  const double mean = sum / n;
  const double var = sum2 / n - mean * mean;
  // Tolerances are 5 standard errors: SE(mean) = 1/sqrt(n) = 2.2e-3, SE(std) = 1/sqrt(2n) = 1.6e-3,
  // SE(skewness) = sqrt(6/n) = 5.5e-3, SE(kurtosis) = sqrt(24/n) = 1.1e-2,
  // SE(P(|x|<1)) = sqrt(p(1-p)/n) = 1.0e-3.
  CHECK(std::abs(mean) < 0.0112);
  CHECK(std::abs(std::sqrt(var) - 1.0) < 0.008);
  CHECK(std::abs(sum3 / n) < 0.028);
  CHECK(std::abs(sum4 / n - 3.0) < 0.055);
  CHECK(std::abs(static_cast<double>(within_one_sigma) / n - 0.682689) < 0.0052);
}

TEST_CASE(
    "Rng::Uniform lies in the unit interval with mean 1/2, streams of two vehicles are "
    "uncorrelated") {
  Rng u(StreamSeed(1, HashId("cf1"), 1));
  Rng v(StreamSeed(1, HashId("cf2"), 1));
  const int n = 200000;
  double su = 0, sv = 0, suv = 0;
  for (int i = 0; i < n; ++i) {
    const double x = u.Uniform(), y = v.Uniform();
    REQUIRE(x > 0.0);
    REQUIRE(x <= 1.0);
    su += x;
    sv += y;
    suv += (x - 0.5) * (y - 0.5);
  }
  // SE(mean) = sqrt(1/12/n) = 6.5e-4; SE of the covariance = (1/12)/sqrt(n) = 1.9e-4.
  CHECK(std::abs(su / n - 0.5) < 0.0033);
  CHECK(std::abs(sv / n - 0.5) < 0.0033);
  CHECK(std::abs(suv / n) < 0.001);
}

}  // namespace
}  // namespace cfswarm
