// The measurement windows of a run's summary metrics (recorder/standard.hpp SummaryRecorder),
// scenario keys [output.summary]. The defaults are the seed study's choice (its paper measures the
// mid-span of a 160 m track with a wheel at 200 km/h): they are options, not constants.
#pragma once

namespace trackdyn::recorder {

struct SummaryWindows {
  /// m: mean_contact_deflection_m averages the rail deflection under wheel 0 while
  /// |x_wheel - x_mid| <= contact_half_width.
  double contact_half_width = 14.0;
  /// m: max_midspan_acceleration_passage_m_per_s2 is the largest |a(x_mid)| while
  /// |x_wheel - x_mid| <= passage_half_width.
  double passage_half_width = 5.6;
  /// The entry window [0, entry_fraction T] (entry frequency, entry acceleration, and the wheelset
  /// frequency over [0.05 s, entry_fraction T - 0.01 s]) and the exit window [exit_fraction T, T]
  /// (residual acceleration), T the run's duration; 0 < entry_fraction <= exit_fraction < 1.
  double entry_fraction = 1.0 / 3.0;
  double exit_fraction = 2.0 / 3.0;
};

}  // namespace trackdyn::recorder
