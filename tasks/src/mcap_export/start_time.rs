//! The log time of `t = 0` given as an RFC 3339 date and time (`2026-12-17T09:30:00Z`,
//! `2026-12-17T10:30:00.25+01:00`), parsed by hand: the grammar is a fixed layout of digits,
//! and a dependency for it would bring more than it saves.
//!
//! Accepted: `YYYY-MM-DD`, then `T` (or `t`, or one space), `hh:mm:ss`, an optional fraction of
//! 1 to 9 digits (nanoseconds), and `Z` (or `z`) or an offset `+hh:mm` / `-hh:mm`. Refused with
//! the reason: anything else, a day the month does not have, a leap second (`:60`, which Unix
//! time cannot hold), a time before 1970-01-01T00:00:00Z, or from 2106-02-07T06:28:16Z on (the
//! u32 seconds of the messages' timestamps).

use thiserror::Error;

/// Why a start time is refused.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error(
    "`{text}`: {what}; expected an RFC 3339 date and time such as 2026-12-17T09:30:00Z or 2026-12-17T10:30:00.5+01:00"
)]
pub struct StartTimeError {
    pub text: String,
    pub what: String,
}

/// Nanoseconds from 1970-01-01T00:00:00Z to the time `text` names.
pub fn parse_rfc3339(text: &str) -> Result<u64, StartTimeError> {
    let err = |what: &str| StartTimeError { text: text.to_string(), what: what.to_string() };
    let b = text.as_bytes();
    let digits = |from: usize, n: usize, what: &str| -> Result<u32, StartTimeError> {
        let part = b.get(from..from + n).filter(|p| p.iter().all(u8::is_ascii_digit)).ok_or_else(|| err(what))?;
        Ok(part.iter().fold(0, |v, d| v * 10 + u32::from(d - b'0')))
    };
    let expect = |at: usize, allowed: &[u8], what: &str| -> Result<u8, StartTimeError> {
        b.get(at).copied().filter(|c| allowed.contains(c)).ok_or_else(|| err(what))
    };
    let year = digits(0, 4, "the year is not 4 digits")?;
    expect(4, b"-", "expected `-` after the year")?;
    let month = digits(5, 2, "the month is not 2 digits")?;
    expect(7, b"-", "expected `-` after the month")?;
    let day = digits(8, 2, "the day is not 2 digits")?;
    expect(10, b"Tt ", "expected `T` between the date and the time")?;
    let hour = digits(11, 2, "the hour is not 2 digits")?;
    expect(13, b":", "expected `:` after the hour")?;
    let minute = digits(14, 2, "the minutes are not 2 digits")?;
    expect(16, b":", "expected `:` after the minutes")?;
    let second = digits(17, 2, "the seconds are not 2 digits")?;
    let mut at = 19;
    let mut nanos: u64 = 0;
    if b.get(at) == Some(&b'.') {
        let n = b[at + 1..].iter().take_while(|c| c.is_ascii_digit()).count();
        if n == 0 || n > 9 {
            return Err(err("the fraction of a second needs 1 to 9 digits (nanoseconds)"));
        }
        let frac = digits(at + 1, n, "the fraction of a second")?;
        nanos = u64::from(frac) * 10u64.pow(9 - n as u32);
        at += 1 + n;
    }
    let offset_s: i64 = match b.get(at) {
        Some(b'Z' | b'z') => {
            at += 1;
            0
        }
        Some(&sign @ (b'+' | b'-')) => {
            let oh = digits(at + 1, 2, "the offset's hours are not 2 digits")?;
            expect(at + 3, b":", "expected `:` in the offset")?;
            let om = digits(at + 4, 2, "the offset's minutes are not 2 digits")?;
            if oh > 23 || om > 59 {
                return Err(err("the offset is out of range (at most 23:59)"));
            }
            at += 6;
            let s = i64::from(oh * 3600 + om * 60);
            if sign == b'+' {
                s
            } else {
                -s
            }
        }
        _ => return Err(err("expected `Z` or an offset such as +01:00 after the time")),
    };
    if at != b.len() {
        return Err(err("unexpected text after the offset"));
    }
    if !(1..=12).contains(&month) {
        return Err(err("the month is not 01 to 12"));
    }
    if day == 0 || day > days_in_month(year, month) {
        return Err(err("the month has no such day"));
    }
    if hour > 23 || minute > 59 {
        return Err(err("the hour or minutes are out of range"));
    }
    if second == 60 {
        return Err(err("a leap second (:60) has no Unix time"));
    }
    if second > 59 {
        return Err(err("the seconds are out of range"));
    }
    let local = days_from_civil(year, month, day) * 86_400
        + i64::from(hour) * 3600
        + i64::from(minute) * 60
        + i64::from(second);
    let utc = local - offset_s;
    if utc < 0 {
        return Err(err("it is before 1970-01-01T00:00:00Z, where log times start"));
    }
    if utc >= 1 << 32 {
        return Err(err("it is past 2106-02-07T06:28:15Z, the last second a message timestamp holds"));
    }
    Ok(utc as u64 * 1_000_000_000 + nanos)
}

fn is_leap(year: u32) -> bool {
    (year % 4 == 0 && year % 100 != 0) || year % 400 == 0
}

fn days_in_month(year: u32, month: u32) -> u32 {
    match month {
        2 if is_leap(year) => 29,
        2 => 28,
        4 | 6 | 9 | 11 => 30,
        _ => 31,
    }
}

/// Days from 1970-01-01 to the given day of the proleptic Gregorian calendar (H. Hinnant's
/// `days_from_civil`: years counted from March, so the leap day ends the year).
fn days_from_civil(year: u32, month: u32, day: u32) -> i64 {
    let y = i64::from(year) - i64::from(month <= 2);
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let mp = i64::from((month + 9) % 12);
    let doy = (153 * mp + 2) / 5 + i64::from(day) - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_epoch_and_known_dates() {
        assert_eq!(parse_rfc3339("1970-01-01T00:00:00Z"), Ok(0));
        // 2000-03-01: 30 years of 365 days + 7 leap days (72..96) + Jan 31 + Feb 29 (2000 is leap).
        let days = 30 * 365 + 7 + 31 + 29;
        assert_eq!(parse_rfc3339("2000-03-01T00:00:00Z"), Ok(days * 86_400 * 1_000_000_000));
        assert_eq!(parse_rfc3339("1970-01-01T01:00:00+01:00"), Ok(0));
        assert_eq!(parse_rfc3339("1970-01-01 00:00:01.5z"), Ok(1_500_000_000));
        assert_eq!(parse_rfc3339("2106-02-07T06:28:15Z"), Ok(u64::from(u32::MAX) * 1_000_000_000));
    }

    #[test]
    fn bad_times_say_why() {
        for (text, why) in [
            ("2026-02-29T00:00:00Z", "no such day"),
            ("2026-12-17T24:00:00Z", "out of range"),
            ("2016-12-31T23:59:60Z", "leap second"),
            ("2026-12-17T09:30:00", "expected `Z`"),
            ("2026-12-17", "expected `T`"),
            ("1969-12-31T23:59:59Z", "before 1970"),
            ("2106-02-07T06:28:16Z", "past 2106"),
            ("2026-12-17T09:30:00.1234567891Z", "1 to 9 digits"),
            ("2026-12-17T09:30:00Zjunk", "unexpected text"),
            ("now!", "year"),
        ] {
            let e = parse_rfc3339(text).expect_err(text);
            assert!(e.to_string().contains(why), "{text}: {e}");
        }
    }
}
