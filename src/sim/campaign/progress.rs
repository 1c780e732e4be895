//! The progress line a campaign shows on a terminal: a bar, the count and an ETA from the
//! rate so far.

use std::time::Duration;

const WIDTH: usize = 30;

fn clock(s: f64) -> String {
    let s = s.max(0.0).round() as u64;
    format!("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
}

/// `[#########.....] done/total  pp %  elapsed h:mm:ss  ETA h:mm:ss`, without a newline.
pub fn line(done: u64, total: u64, elapsed: Duration) -> String {
    let total = total.max(1);
    let share = done.min(total) as f64 / total as f64;
    let filled = (share * WIDTH as f64).floor() as usize;
    let t = elapsed.as_secs_f64();
    let eta = if done == 0 {
        "?".to_string()
    } else {
        clock(t / done as f64 * (total - done.min(total)) as f64)
    };
    format!(
        "[{}{}] {done}/{total} {:5.1} %  elapsed {}  ETA {eta}",
        "#".repeat(filled),
        ".".repeat(WIDTH - filled),
        100.0 * share,
        clock(t)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bar_fills_and_the_eta_follows_the_rate() {
        let l = line(0, 10, Duration::from_secs(3));
        assert!(
            l.starts_with(&format!("[{}] 0/10   0.0 %", ".".repeat(WIDTH))),
            "{l}"
        );
        assert!(l.ends_with("ETA ?"), "{l}");
        // 5 of 20 in 10 s: 15 more at 2 s each.
        let l = line(5, 20, Duration::from_secs(10));
        assert!(
            l.contains("5/20  25.0 %  elapsed 0:00:10  ETA 0:00:30"),
            "{l}"
        );
        assert!(
            l.starts_with(&format!("[{}{}]", "#".repeat(7), ".".repeat(23))),
            "{l}"
        );
        let l = line(20, 20, Duration::from_secs(4000));
        assert!(
            l.contains(&"#".repeat(WIDTH)) && l.ends_with("elapsed 1:06:40  ETA 0:00:00"),
            "{l}"
        );
    }
}
