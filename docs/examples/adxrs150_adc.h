/* Rate of the gyro chain "adxrs150_adc" from its ADC codes: constants for the firmware.
 * Written by gyrochain 0.1.0 (export --format c-header) on 2026-12-23.
 * Design file: designs/adxrs150_adc.json
 * Calibration: none; the figures are the design's predicted ones (sensitivity and null at
 *   the output node from the netlist solver)
 * Output node: adc. Units: rate in deg/s, voltages in V, codes in LSB of the ADC (code 0 at GYROCHAIN_ADC_MIN_V).
 * C99; the map is rate = GYROCHAIN_SCALE * x + GYROCHAIN_OFFSET_DPS (gyrochain's Eq. 6.10), the
 * same arithmetic gyrochain does, so the same inputs give the same doubles. */
#ifndef GYROCHAIN_ADXRS150_ADC_H
#define GYROCHAIN_ADXRS150_ADC_H

#define GYROCHAIN_FULL_SCALE_DPS 150.0 /* the part's rated range after REXT, +/- (deg/s) */
#define GYROCHAIN_RANGE_MIN_DPS (-150.0) /* the usable range at adc, low side, set by the ADXRS150's rated range +/-150 deg/s (deg/s) */
#define GYROCHAIN_RANGE_MAX_DPS 150.0 /* the usable range at adc, high side, set by the ADXRS150's rated range +/-150 deg/s (deg/s) */
#define GYROCHAIN_NULL_V 1.6666500001666649 /* null at adc (V) */
#define GYROCHAIN_SENSITIVITY_V_PER_DPS 0.00833325000083196 /* sensitivity at adc (V per deg/s) */
#define GYROCHAIN_ADC_BITS 12 /* resolution (bits) */
#define GYROCHAIN_ADC_MIN_V 0.0 /* input voltage of code 0 (V) */
#define GYROCHAIN_ADC_MAX_V 3.3 /* input voltage of full scale, code 2^bits (V) */
#define GYROCHAIN_ADC_SAMPLE_RATE_HZ 1000.0 /* conversion rate (Hz) */
#define GYROCHAIN_ADC_LSB_V 0.0008056640625 /* one code (V) */
#define GYROCHAIN_SCALE 0.09668065429689084 /* deg/s per code */
#define GYROCHAIN_OFFSET_DPS (-200.00000000003274) /* deg/s at code = 0 */

/* Rate (deg/s) of one ADC code. */
static inline double gyrochain_rate_dps(double code) {
  return GYROCHAIN_SCALE * code + GYROCHAIN_OFFSET_DPS;
}

#endif /* GYROCHAIN_ADXRS150_ADC_H */
