// TimerTable: one entry per name, scopes accumulate wall time and calls, and the report lists the
// effects and phases that ran with their share of wall time. No timing is asserted beyond
// "elapsed time is not negative and at least what was slept" (DESIGN.md §6).
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "core/timers.h"

using namespace airgrain;
using Kind = TimerTable::Kind;

TEST(TimerTable, AddAndFindDeduplicateByName) {
  TimerTable t;
  EXPECT_EQ(t.find("contacts"), -1);
  const int a = t.add("contacts", Kind::phase, "contact forces");
  const int b = t.add("air drag", Kind::effect);
  EXPECT_NE(a, b);
  EXPECT_EQ(t.add("contacts", Kind::effect, "other"), a) << "a name is registered once";
  EXPECT_EQ(t.find("contacts"), a);
  EXPECT_EQ(t.find("air drag"), b);
  ASSERT_EQ(t.entries().size(), 2u);
  EXPECT_EQ(t.entries()[a].kind, Kind::phase) << "the first registration stays";
  EXPECT_EQ(t.entries()[a].description, "contact forces");
}

TEST(TimerTable, ScopeAccumulatesTimeAndCalls) {
  TimerTable t;
  const int h = t.add("output", Kind::phase);
  Stopwatch outside;
  for (int k = 0; k < 3; ++k) {
    auto s = t.scope(h);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  const double total = outside.seconds();
  const auto& e = t.entries()[h];
  EXPECT_EQ(e.calls, 3);
  // steady_clock is monotonic: three 2 ms sleeps take at least 6 ms, and no more than the time
  // measured around them.
  EXPECT_GE(e.seconds, 0.006);
  EXPECT_LE(e.seconds, total);
  { TimerTable::Scope unregistered(t, -1); } // a disabled effect's scope records nothing
  EXPECT_EQ(t.entries()[h].calls, 3);
  const double before = e.seconds;
  t.add_time(h, 1.0);
  EXPECT_EQ(t.entries()[h].calls, 4);
  EXPECT_EQ(t.entries()[h].seconds, before + 1.0);
  t.reset_times();
  EXPECT_EQ(t.entries()[h].calls, 0);
  EXPECT_EQ(t.entries()[h].seconds, 0.0);
  EXPECT_EQ(t.entries().size(), 1u) << "reset keeps the registrations";
}

TEST(TimerTable, ReportListsEntriesThatRanWithTheirShare) {
  TimerTable t;
  const int contacts = t.add("contacts", Kind::phase);
  const int drag = t.add("air_drag", Kind::effect);
  t.add("never_ran", Kind::effect);
  t.add("idle_phase", Kind::phase);
  t.add_time(contacts, 3.0);
  t.add_time(drag, 1.0);
  const std::string r = t.report(4.0);
  EXPECT_NE(r.find("contacts"), std::string::npos) << r;
  EXPECT_NE(r.find("air_drag"), std::string::npos) << r;
  EXPECT_EQ(r.find("never_ran"), std::string::npos) << "zero-call entries are skipped:\n" << r;
  EXPECT_EQ(r.find("idle_phase"), std::string::npos) << r;
  EXPECT_NE(r.find("75.00 %"), std::string::npos) << "3 s of 4 s:\n" << r;
  EXPECT_NE(r.find("25.00 %"), std::string::npos) << r;
  EXPECT_LT(r.find("effects"), r.find("air_drag"));
  EXPECT_LT(r.find("air_drag"), r.find("phases")) << "effects first, then phases:\n" << r;
  EXPECT_LT(r.find("phases"), r.find("contacts"));
  EXPECT_NE(t.report(0.0).find("0.00 %"), std::string::npos) << "no division by zero wall time";
}

TEST(Stopwatch, IsMonotonicAndRestarts) {
  Stopwatch outer, w;
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const double a = w.seconds();
  EXPECT_GE(a, 0.005);
  EXPECT_GE(w.seconds(), a);
  w.restart();
  const double since_restart = w.seconds();
  const double since_start = outer.seconds();
  EXPECT_GE(since_restart, 0.0);
  // `outer` started before the 5 ms sleep and was read after `w`: by monotonicity its reading
  // exceeds the restarted one by at least the sleep.
  EXPECT_GE(since_start - since_restart, 0.005);
}
