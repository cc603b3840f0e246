//! Whole-document tests: structure, geometry, determinism, bad data.

use crate::*;

/// Checks that `svg` is well-formed XML as far as this crate writes it:
/// balanced tags, quoted attributes, escaped text, one `<svg>` root.
fn assert_well_formed(svg: &str) {
    let body = svg
        .strip_prefix("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n")
        .expect("xml declaration");
    let mut stack: Vec<String> = Vec::new();
    let mut rest = body;
    let mut roots = 0;
    while let Some(open) = rest.find('<') {
        let text = &rest[..open];
        assert!(!text.contains('>'), "stray '>' in {text:?}");
        check_entities(text);
        let close = rest[open..].find('>').expect("unclosed tag") + open;
        let tag = &rest[open + 1..close];
        assert!(!tag.contains('<'), "nested '<' in {tag:?}");
        assert_eq!(
            tag.matches('"').count() % 2,
            0,
            "unbalanced quotes in {tag:?}"
        );
        check_entities(tag);
        if let Some(name) = tag.strip_prefix('/') {
            assert_eq!(stack.pop().as_deref(), Some(name), "mismatched </{name}>");
        } else {
            let name: String = tag
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric())
                .collect();
            assert!(!name.is_empty(), "bad tag {tag:?}");
            if stack.is_empty() {
                roots += 1;
                assert_eq!(name, "svg");
            }
            if !tag.ends_with('/') {
                stack.push(name);
            }
        }
        rest = &rest[close + 1..];
    }
    assert!(rest.trim().is_empty());
    assert!(stack.is_empty(), "unclosed {stack:?}");
    assert_eq!(roots, 1);
    assert!(
        !svg.contains("NaN") && !svg.contains("inf"),
        "non-finite number"
    );
}

fn check_entities(s: &str) {
    for (i, _) in s.match_indices('&') {
        let ent = &s[i..];
        assert!(
            ["&amp;", "&lt;", "&gt;", "&quot;", "&apos;"]
                .iter()
                .any(|e| ent.starts_with(e)),
            "raw '&' in {s:?}"
        );
    }
}

/// Attribute `name` of an element's markup.
fn attr<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let start = tag.find(&key)? + key.len();
    Some(&tag[start..start + tag[start..].find('"')?])
}

fn elements<'a>(svg: &'a str, name: &str) -> Vec<&'a str> {
    let open = format!("<{name} ");
    svg.match_indices(&open)
        .map(|(i, _)| &svg[i..i + svg[i..].find('>').unwrap()])
        .collect()
}

/// Plot-area rectangles (the frames: no fill, dark outline).
fn frames(svg: &str) -> Vec<[f64; 4]> {
    elements(svg, "rect")
        .into_iter()
        .filter(|r| r.contains("fill=\"none\" stroke=\"#333333\""))
        .map(|r| {
            let v = |n| attr(r, n).unwrap().parse::<f64>().unwrap();
            [v("x"), v("y"), v("x") + v("width"), v("y") + v("height")]
        })
        .collect()
}

fn polyline_points(tag: &str) -> Vec<(f64, f64)> {
    attr(tag, "points")
        .unwrap()
        .split(' ')
        .map(|p| {
            let (x, y) = p.split_once(',').unwrap();
            (x.parse().unwrap(), y.parse().unwrap())
        })
        .collect()
}

fn sine(n: usize, phase: f64) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let t = i as f64 / (n - 1) as f64;
            (t, (6.0 * t + phase).sin())
        })
        .collect()
}

fn sample_figure() -> Figure {
    Figure::new("time (s)")
        .title("A & B <test>")
        .panel(
            Panel::new("position (m)")
                .title("position")
                .series(Series::new(sine(500, 0.0)).color(Color::RED).label("plant"))
                .series(
                    Series::new(sine(500, 0.3))
                        .color(Color::BLUE)
                        .dash(Dash::Dashed)
                        .label("reference"),
                ),
        )
        .panel(
            Panel::new("acceleration (m/s²)")
                .y_bounds(Bounds::Fixed(-0.5, 0.5))
                .series(Series::steps(sine(50, 1.0)).label("u"))
                .rule(Rule::horizontal(0.0))
                .note(Note::new(0.5, 0.25, "inside"))
                .note(Note::new(0.5, 5.0, "outside")),
        )
        .mark_x(Rule::vertical(0.4).label("switch"))
}

#[test]
fn figures_are_well_formed_and_deterministic() {
    let svg = sample_figure().to_svg();
    assert_well_formed(&svg);
    assert_eq!(svg, sample_figure().to_svg());
    assert!(svg.contains("A &amp; B &lt;test&gt;"));
    assert_eq!(frames(&svg).len(), 2);
    assert!(svg.contains("acceleration (m/s²)"));
    assert!(svg.contains(">switch</text>"));
    assert_eq!(
        svg.matches(">switch</text>").count(),
        1,
        "marker label once"
    );
    assert!(svg.contains(">inside</text>") && !svg.contains(">outside</text>"));
}

#[test]
fn lines_stay_inside_their_plot_area() {
    let svg = sample_figure().to_svg();
    let fr = frames(&svg);
    let lines = elements(&svg, "polyline");
    assert!(lines.len() >= 3);
    // Panels are drawn in order, each frame after its content: attribute
    // every polyline to the frame that follows it.
    let mut k = 0;
    for (i, _) in svg.match_indices("<polyline ") {
        while svg[..i].matches("fill=\"none\" stroke=\"#333333\"").count() > k {
            k += 1;
        }
        let f = fr[k];
        let tag = &svg[i..i + svg[i..].find('>').unwrap()];
        for (x, y) in polyline_points(tag) {
            assert!(
                x >= f[0] - 0.01 && x <= f[2] + 0.01 && y >= f[1] - 0.01 && y <= f[3] + 0.01,
                "({x}, {y}) outside {f:?}"
            );
        }
    }
    // The fixed ±0.5 range cuts the ±1 staircase: clipped parts reach the
    // frame's top and bottom edges.
    let bottom = fr[1];
    let touches = lines
        .iter()
        .flat_map(|l| polyline_points(l))
        .filter(|&(_, y)| (y - bottom[1]).abs() < 0.01 || (y - bottom[3]).abs() < 0.01)
        .count();
    assert!(touches >= 2);
}

#[test]
fn data_ends_map_to_the_frame_edges_on_tight_axes() {
    let svg = XyPlot::new("x", "y")
        .x_bounds(Bounds::Tight)
        .y_bounds(Bounds::Tight)
        .series(Series::new([(0.0, 0.0), (1.0, 2.0)]))
        .to_svg();
    let f = frames(&svg)[0];
    let pts = polyline_points(elements(&svg, "polyline")[0]);
    assert_eq!(pts, vec![(f[0], f[3]), (f[2], f[1])]);
}

#[test]
fn non_finite_points_break_the_line() {
    let pts = vec![
        (0.0, 0.0),
        (1.0, 1.0),
        (2.0, f64::NAN),
        (3.0, 1.0),
        (4.0, 0.0),
        (f64::INFINITY, 3.0),
        (5.0, f64::NEG_INFINITY),
        (6.0, 2.0),
    ];
    let svg = XyPlot::new("x", "y").series(Series::new(pts)).to_svg();
    assert_well_formed(&svg);
    assert_eq!(elements(&svg, "polyline").len(), 2);
    assert_eq!(
        elements(&svg, "circle").len(),
        1,
        "isolated point drawn as a dot"
    );
}

#[test]
fn empty_and_constant_data_still_render() {
    let empty = Figure::new("t (s)")
        .panel(Panel::new("v (m/s)").series(Series::new([])))
        .to_svg();
    assert_well_formed(&empty);
    assert!(elements(&empty, "polyline").is_empty());
    let none = Figure::new("t (s)").to_svg();
    assert_well_formed(&none);
    let constant = Figure::new("t (s)")
        .panel(Panel::new("v (m/s)").series(Series::new(
            (0..10).map(|i| (1.0, f64::from(i) * 0.0 + 3.0)),
        )))
        .to_svg();
    assert_well_formed(&constant);
    let nan_only = XyPlot::new("x", "y")
        .series(Series::new([(f64::NAN, 1.0)]))
        .to_svg();
    assert_well_formed(&nan_only);
    let absurd = XyPlot::new("x", "y")
        .size(f64::NAN, -5.0)
        .series(Series::new([(-1e308, 0.0), (1e308, 1.0), (0.5, 1e-300)]))
        .to_svg();
    assert_well_formed(&absurd);
}

#[test]
fn areas_are_clipped_and_listed_in_the_legend() {
    let square = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
    let svg = XyPlot::new("v0 (m/s)", "vf (m/s)")
        .x_bounds(Bounds::Fixed(0.0, 2.0))
        .y_bounds(Bounds::Fixed(0.0, 2.0))
        .area(
            Area::new(square)
                .ring([(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)])
                .fill(Some(Color::CYAN), 0.3)
                .outline(Some(Stroke::new(Color::BLUE, 1.0)))
                .label("region"),
        )
        .legend(LegendPos::Outside)
        .to_svg();
    assert_well_formed(&svg);
    let f = frames(&svg)[0];
    let path = elements(&svg, "path")[0];
    let d = attr(path, "d").unwrap();
    assert_eq!(d.matches('M').count(), 2, "{d}");
    for pair in d.split(['M', 'L', 'Z']).filter(|s| !s.is_empty()) {
        let (x, y) = pair.split_once(' ').unwrap();
        let (x, y): (f64, f64) = (x.parse().unwrap(), y.parse().unwrap());
        assert!(x >= f[0] - 0.01 && x <= f[2] + 0.01 && y >= f[1] - 0.01 && y <= f[3] + 0.01);
    }
    assert!(svg.contains(">region</text>"));
    // The outside legend sits right of the frame.
    let legend_box = elements(&svg, "rect")
        .into_iter()
        .find(|r| r.contains("fill-opacity=\"0.85\""))
        .unwrap();
    assert!(attr(legend_box, "x").unwrap().parse::<f64>().unwrap() > f[2]);
}

#[test]
fn equal_aspect_gives_equal_scales() {
    let svg = XyPlot::new("x (m)", "y (m)")
        .aspect(Aspect::Equal)
        .x_bounds(Bounds::Fixed(0.0, 4.0))
        .y_bounds(Bounds::Fixed(0.0, 1.0))
        .series(Series::new([(0.0, 0.0), (4.0, 1.0)]))
        .to_svg();
    let f = frames(&svg)[0];
    let (w, h) = (f[2] - f[0], f[3] - f[1]);
    assert!((w / 4.0 - h).abs() < 0.02, "{w} × {h}");
}

#[test]
fn auto_legend_avoids_the_data() {
    // A line along the top edge: the legend must go to a bottom corner.
    let svg = XyPlot::new("x", "y")
        .series(Series::new([(0.0, 1.0), (1.0, 1.0), (1.0, 0.95), (0.0, 0.95)]).label("top"))
        .series(Series::new([(0.0, 0.0), (0.0, 0.2)]).label("left"))
        .y_bounds(Bounds::Fixed(0.0, 1.0))
        .to_svg();
    let f = frames(&svg)[0];
    let legend_box = elements(&svg, "rect")
        .into_iter()
        .find(|r| r.contains("fill-opacity=\"0.85\""))
        .unwrap();
    let x: f64 = attr(legend_box, "x").unwrap().parse().unwrap();
    let y: f64 = attr(legend_box, "y").unwrap().parse().unwrap();
    assert!(
        y > 0.5 * (f[1] + f[3]) && x > 0.5 * (f[0] + f[2]),
        "legend at ({x}, {y})"
    );
}

#[test]
fn grids_nest_their_charts() {
    let a = XyPlot::new("x", "y").series(Series::new([(0.0, 0.0), (1.0, 1.0)]));
    let svg = Grid::new(2)
        .title("grid")
        .plot(a.clone())
        .plot(a.clone().title("second"))
        .figure(sample_figure())
        .to_svg();
    assert_well_formed(&svg);
    assert_eq!(svg.matches("<svg ").count(), 4);
    assert_eq!(svg.matches("<?xml").count(), 1);
    assert_eq!(
        svg,
        Grid::new(2)
            .title("grid")
            .plot(a.clone())
            .plot(a.title("second"))
            .figure(sample_figure())
            .to_svg()
    );
}

#[test]
fn a_category_axis_names_its_ticks_and_leaves_out_those_outside_the_range() {
    let rows = vec![
        (3.0, "feeder-1".to_string()),
        (2.0, "engine <2>".to_string()),
        (1.0, "output".to_string()),
        (9.0, "far away".to_string()),
    ];
    let svg = Figure::new("time (s)")
        .panel(
            Panel::new("module")
                .y_bounds(Bounds::Fixed(0.5, 3.5))
                .y_categories(rows)
                .series(Series::new([(0.0, 1.0), (1.0, 3.0)])),
        )
        .to_svg();
    assert_well_formed(&svg);
    assert!(svg.contains(">feeder-1<") && svg.contains(">output<"));
    assert!(svg.contains(">engine &lt;2&gt;<"), "names are escaped");
    assert!(!svg.contains("far away"));
    // No numeric y ticks: the only tick labels are the names and the x axis's.
    assert!(!svg.contains(">1.5<") && !svg.contains(">2.5<"));
    let ticks = Axis::new("rows")
        .categories(vec![(2.0, "b".into()), (1.0, "a".into())])
        .ticks_in(0.0, 5.0, 5);
    assert_eq!(ticks.values, vec![1.0, 2.0]);
    assert_eq!(
        (ticks.label(1.0), ticks.label(2.0)),
        ("a".into(), "b".into())
    );
    assert_eq!(nice_ticks(0.0, 5.0, 5).label(2.0), "2");
}
