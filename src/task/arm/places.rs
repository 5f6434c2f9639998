//! Where an object may start: on the first table's top, clear of the fixtures standing on it,
//! or on a fixture (a shelf's top, a bin's floor). The geometry both the scene's check (a
//! placement that would start an object off the table or inside a fixture is refused) and its
//! build (an object placed `on:` a fixture) use.

use super::config::{ArmScene, BoxFixture, Fixture, Shape};

/// An axis-aligned rectangle of the table plane: x range, y range, m.
pub(super) type Rect = [[f64; 2]; 2];

impl Shape {
    /// The radius of the object's footprint about its centre at any yaw, m.
    pub(super) fn radius_xy(&self) -> f64 {
        match *self {
            Shape::Box([hx, hy, _]) => hx.hypot(hy),
            Shape::Sphere(r) | Shape::Cylinder([r, _]) | Shape::Capsule([r, _]) => r,
        }
    }
}

impl Fixture {
    /// The rectangle the fixture covers on the table (a turned box's bounding one) and the
    /// heights it spans; `top` is the first table's top, where a bin stands.
    pub(super) fn footprint(&self, top: f64) -> (Rect, [f64; 2]) {
        match self {
            Fixture::Box(BoxFixture { at, half, yaw }) => {
                let (s, c) = yaw.sin_cos();
                let ex = (c * half[0]).abs() + (s * half[1]).abs();
                let ey = (s * half[0]).abs() + (c * half[1]).abs();
                (
                    [[at[0] - ex, at[0] + ex], [at[1] - ey, at[1] + ey]],
                    [at[2] - half[2], at[2] + half[2]],
                )
            }
            Fixture::Bin(b) => {
                let [ix, iy] = b.inner_half;
                let (ex, ey) = (ix + b.wall, iy + b.wall);
                let [cx, cy] = b.centre;
                (
                    [[cx - ex, cx + ex], [cy - ey, cy + ey]],
                    [top, top + b.floor + b.height],
                )
            }
        }
    }

    /// Where an object set on the fixture rests: the centre of the surface it stands on (a
    /// box's top, a bin's floor), and the half size of that surface an object's footprint must
    /// stay within (a bin's inside; a turned box's narrower half, which fits at any yaw).
    pub(super) fn support(&self, top: f64) -> ([f64; 3], f64) {
        match self {
            Fixture::Box(BoxFixture { at, half, .. }) => {
                ([at[0], at[1], at[2] + half[2]], half[0].min(half[1]))
            }
            Fixture::Bin(b) => (
                [b.centre[0], b.centre[1], top + b.floor],
                b.inner_half[0].min(b.inner_half[1]),
            ),
        }
    }
}

/// Whether two rectangles overlap with area (touching edges do not).
fn overlap(a: &Rect, b: &Rect) -> bool {
    a[0][0] < b[0][1] && b[0][0] < a[0][1] && a[1][0] < b[1][1] && b[1][0] < a[1][1]
}

fn show(r: &Rect) -> String {
    format!(
        "x in [{:.3}, {:.3}], y in [{:.3}, {:.3}]",
        r[0][0], r[0][1], r[1][0], r[1][1]
    )
}

impl ArmScene {
    /// The rectangle objects without a rule of their own are drawn in: ±`placement.range_m`
    /// around the first table's centre.
    pub(super) fn default_region(&self) -> Option<Rect> {
        let (_, t) = self.tables.0.first()?;
        let r = self.placement.range_m;
        Some([
            [t.centre[0] - r, t.centre[0] + r],
            [t.centre[1] - r, t.centre[1] + r],
        ])
    }

    /// Why an object of `shape` whose centre is drawn in `area` (a point is an area of no size)
    /// could start off the first table or inside a fixture standing on it, if it could.
    pub(super) fn start_unsafe(&self, name: &str, shape: &Shape, area: &Rect) -> Option<String> {
        let (table, t) = self.tables.0.first()?;
        let top = t.top_z;
        let on_table: Rect = [
            [t.centre[0] - t.half[0], t.centre[0] + t.half[0]],
            [t.centre[1] - t.half[1], t.centre[1] + t.half[1]],
        ];
        let inside = |v: f64, r: [f64; 2]| v >= r[0] && v <= r[1];
        let drawn = if area[0][0] == area[0][1] && area[1][0] == area[1][1] {
            format!("its centre is at ({:.3}, {:.3})", area[0][0], area[1][0])
        } else {
            format!("its centre is drawn in {}", show(area))
        };
        let corners_on = [0, 1]
            .iter()
            .all(|&i| inside(area[0][i], on_table[0]) && inside(area[1][i], on_table[1]));
        if !corners_on {
            return Some(format!(
                "`{name}` could start off the table: {drawn}, and the table `{table}`, where \
                 objects are placed, covers {}",
                show(&on_table)
            ));
        }
        let rad = shape.radius_xy();
        let grown: Rect = [
            [area[0][0] - rad, area[0][1] + rad],
            [area[1][0] - rad, area[1][1] + rad],
        ];
        let height = [top, top + 2.0 * shape.half()[2] + self.placement.drop_m];
        for (f, fixture) in self.fixtures.iter() {
            let (foot, z) = fixture.footprint(top);
            if z[0] < height[1] && height[0] < z[1] && overlap(&grown, &foot) {
                return Some(format!(
                    "`{name}` could start inside the fixture `{f}`: {drawn} and its footprint \
                     reaches {rad:.3} m from it, and `{f}` covers {} on the table; keep the \
                     placement that far clear of it, or start on it with \
                     `placement: {{ on: {f} }}`",
                    show(&foot)
                ));
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::arm::config::Bin;

    #[test]
    fn a_turned_box_covers_its_bounding_rectangle() {
        let f = Fixture::Box(BoxFixture {
            at: [0.0, 0.0, 0.9],
            half: [0.1, 0.05, 0.01],
            yaw: std::f64::consts::FRAC_PI_2,
        });
        let (r, z) = f.footprint(0.8);
        assert!((r[0][1] - 0.05).abs() < 1e-12 && (r[1][1] - 0.1).abs() < 1e-12);
        assert!((z[0] - 0.89).abs() < 1e-12 && (z[1] - 0.91).abs() < 1e-12);
        assert_eq!(f.support(0.8), ([0.0, 0.0, 0.91], 0.05));
    }

    #[test]
    fn a_bin_stands_on_the_table_and_holds_on_its_floor() {
        let f = Fixture::Bin(Bin {
            centre: [0.0, 0.22],
            inner_half: [0.06, 0.05],
            height: 0.05,
            wall: 0.01,
            floor: 0.01,
        });
        let (r, z) = f.footprint(0.8);
        assert_eq!(z, [0.8, 0.8 + 0.06]);
        assert!((r[1][0] - 0.16).abs() < 1e-12 && (r[0][1] - 0.07).abs() < 1e-12);
        let (at, half) = f.support(0.8);
        assert!((at[2] - 0.81).abs() < 1e-12 && half == 0.05);
    }
}
