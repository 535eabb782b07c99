// Tests of io/number, io/decimal and io/sha256 against strtod and FIPS 180-2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>

#include "io/compensate_csv.h"
#include "io/csv.h"
#include "io/data_batch_reader.h"
#include "io/decimal.h"
#include "io/number.h"
#include "calib/plan.h"
#include "io/rate_series.h"
#include "io/sha256.h"
#include "calib/spec.h"
#include "test_helpers.h"
#include "io/plan_io.h"
#include "io/spec_io.h"
#include "calib/output_kind.h"

namespace gyrocal {
namespace {

using testing::ExpectError;
using testing::TempDir;

const std::string kSource = GYROCAL_SOURCE_DIR;

TEST(Sha256, KnownDigests) {
  // FIPS 180-2 examples.
  Sha256 abc;
  abc.Update("abc", 3);
  EXPECT_EQ(abc.HexDigest(), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  Sha256 empty;
  EXPECT_EQ(empty.HexDigest(), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(Number, ShortestRoundTrip) {
  for (double x : {0.1, 1.0 / 3.0, -2.5e-300, 6.0, 1e22, 0.05 * 3}) {
    double y;
    ASSERT_TRUE(ParseDouble(FormatDouble(x), &y));
    EXPECT_EQ(x, y);
  }
  EXPECT_EQ(FormatDouble(0.05), "0.05");
}

// A controller's milliseconds as seconds, exactly, by moving the point.
TEST(Number, DecimalShiftedIsExact) {
  const auto shifted = [](const std::string& text, int places) {
    std::string out(text.size() + static_cast<size_t>(places) + 2, '#');
    char* end = WriteDecimalShifted(text, places, out.data());
    if (!end) return std::string(out.find_first_not_of('#') == std::string::npos ? "declined" : "declined, but wrote");
    return out.substr(0, static_cast<size_t>(end - out.data()));
  };
  EXPECT_EQ(shifted("10179996.997", 3), "10179.996997");
  EXPECT_EQ(shifted("1000", 3), "1.000");
  EXPECT_EQ(shifted("5", 3), "0.005");
  EXPECT_EQ(shifted("-3.5", 3), "-0.0035");
  EXPECT_EQ(shifted("0.25", 6), "0.00000025");
  EXPECT_EQ(shifted("12", 0), "12");
  EXPECT_EQ(shifted("12.5", 0), "12.5");
  EXPECT_EQ(shifted("1e3", 3), "declined");  // an exponent: nothing written
  EXPECT_EQ(shifted("+1", 3), "declined");
  EXPECT_EQ(shifted("", 3), "declined");
  EXPECT_EQ(shifted(".5", 3), "declined");
  double v;
  ASSERT_TRUE(ParseDouble(shifted("1234567.891", 3), &v));
  EXPECT_DOUBLE_EQ(v, 1234567.891 / 1e3);  // as the values reader computes it
}

// ParsePlainDecimal against strtod (correctly rounded in glibc), bit for
// bit, on the forms data files hold and on the edges of its fast path.
double Strtod(const std::string& text) { return std::strtod(text.c_str(), nullptr); }
// Parses text as a field of a padded buffer (digits before and after it,
// which must not count); returns its length, or -1 when declined.
int Plain(const std::string& text, double* v) {
  std::vector<char> buf(kDecimalReadBehind + text.size() + kDecimalReadAhead, '7');
  char* field = buf.data() + kDecimalReadBehind;
  std::copy(text.begin(), text.end(), field);
  return ParsePlainDecimal(field, field + text.size(), v) ? static_cast<int>(text.size()) : -1;
}

TEST(Number, PlainDecimalMatchesStrtodBitForBit) {
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> mag(-12, 12);
  char text[64];
  int declined = 0;
  for (int i = 0; i < 200000; ++i) {
    const double x = std::pow(10.0, mag(gen)) * (gen() & 1 ? -1 : 1);
    // Shortest round trip, and fixed notation with 0..17 decimals.
    std::string forms[2] = {FormatDouble(x), ""};
    std::snprintf(text, sizeof text, "%.*f", static_cast<int>(gen() % 18), x);
    forms[1] = text;
    for (const std::string& t : forms) {
      double v = 0;
      const int used = Plain(t, &v);
      if (used < 0) {
        ++declined;
        continue;
      }
      ASSERT_EQ(used, static_cast<int>(t.size())) << t;
      const double want = Strtod(t);
      ASSERT_EQ(std::memcmp(&v, &want, 8), 0) << t << " -> " << FormatDouble(v) << " want " << FormatDouble(want);
    }
  }
  // Exponents and long digit strings go to fast_float; most data does not.
  EXPECT_LT(declined, 200000);
  // Edges of the fast path: 2^53 and its neighbours, 16/17/19 digits,
  // halfway cases, signs, no integer or no fraction digits.
  for (const char* t : {"9007199254740992", "9007199254740993", "9007199254740994", "9007199254740995",
                        "1234567890123456", "0.1234567890123456", "123.4567890123456", "1234567890.123456789",
                        "9999999999999999.5", "0.30000000000000004", "2.2250738585072014", "-0", "-0.0", "0",
                        ".5", "5.", "-.25", "00012.5000", "1.7976931348623157", "4.9406564584124654",
                        "12.978853377738375", "-212.98948403648436", "99999.99",
                        // the eight-and-eight digit path and past its 2^53
                        "12345678.12345678", "-99999999.99999999", "9007199.254740993", "90071992.54740992",
                        "00000000.00000001", "-0.00000000", "8.", "-.00000001"}) {
    double v = 0;
    const int used = Plain(t, &v);
    if (used < 0) continue;
    EXPECT_EQ(used, static_cast<int>(std::strlen(t))) << t;
    const double want = Strtod(t);
    EXPECT_EQ(std::memcmp(&v, &want, 8), 0) << t;
  }
  double v;
  EXPECT_EQ(Plain("1e5", &v), -1);           // an exponent: fast_float's
  EXPECT_EQ(Plain("12345678901234567", &v), -1);  // 17 integer digits
  EXPECT_EQ(Plain("0.12345678901234567890", &v), -1);  // 20 digits
  EXPECT_EQ(Plain("+1", &v), -1);
  EXPECT_EQ(Plain("-", &v), -1);
  EXPECT_EQ(Plain("", &v), -1);
  EXPECT_EQ(Plain(".", &v), -1);
  EXPECT_EQ(Plain("inf", &v), -1);
  EXPECT_EQ(Plain("12,5", &v), -1);  // the whole field or nothing
  EXPECT_EQ(Plain("1.2.3", &v), -1);
  EXPECT_EQ(Plain("--5", &v), -1);
  EXPECT_EQ(Plain("1 ", &v), -1);
  EXPECT_EQ(Plain("123.4567890123456789", &v), 20);  // 19 digits in all
  EXPECT_EQ(v, 123.4567890123456789);
  // Nothing outside the field is used, whatever lies around it.
  const char padded[] = "9999999999999999-3.25999999999999999999999999999999999999999999999999999";
  ASSERT_TRUE(ParsePlainDecimal(padded + 16, padded + 21, &v));
  EXPECT_EQ(v, -3.25);
  ASSERT_TRUE(ParsePlainDecimal(padded + 17, padded + 18, &v));
  EXPECT_EQ(v, 3.0);
}

// The reader's fast path (delimiter index) and its general path give the
// same rows, lines and errors: a file of many buffers with comments, blank
// lines, CRLF rows, '+' signs, blanks and exponents scattered through it.

}  // namespace
}  // namespace gyrocal
