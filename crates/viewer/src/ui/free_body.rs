//! The free-body diagram window: the plan view of the hull with each family's force arrow at its point of
//! application and its yaw moment as an arc, numbers beside them; hovering an arrow highlights its family.

use super::settings::ViewerSettings;
use super::view::{color32, Actions, LabView};
use dorsal_core::format::{fixed, signed};
use dorsal_core::model::motion::Model;
use dorsal_lab::lab::free_body::{plan_forces, PlanLayout};
use dorsal_outputs::style::family_color;

/// Size of the diagram (points) where the scene is wide enough ([`diagram_size`]).
pub const DIAGRAM_SIZE: egui::Vec2 = egui::vec2(420.0, 230.0);

/// Where the scene is narrower than this (points; a 1280×720 projector's is 910) the free-body diagram takes at
/// most [`COMPACT_SHARE`] of its width, so that the vehicle at the centre stays in view.
pub const COMPACT_SCENE_WIDTH: f32 = 1100.0;
/// The share of a compact scene's width the free-body diagram takes at most.
pub const COMPACT_SHARE: f32 = 0.36;

/// The diagram's size in a scene of `scene` (points).
pub fn diagram_size(scene: egui::Rect) -> egui::Vec2 {
    if scene.width() >= COMPACT_SCENE_WIDTH {
        return DIAGRAM_SIZE;
    }
    DIAGRAM_SIZE * (COMPACT_SHARE * scene.width() / DIAGRAM_SIZE.x).min(1.0)
}

/// Where the diagram was drawn last (points), kept in the context's memory for tests and tools.
pub fn diagram_rect(ctx: &egui::Context) -> Option<egui::Rect> {
    ctx.data(|d| d.get_temp(diagram_id()))
}

fn diagram_id() -> egui::Id {
    egui::Id::unique("free-body diagram rect")
}

/// The window, at the top left of the scene.
pub fn window(
    ctx: &egui::Context,
    settings: &mut ViewerSettings,
    view: &LabView,
    scene: egui::Rect,
    actions: &mut Actions,
) {
    let size = diagram_size(scene);
    egui::Window::new("Free-body diagram (plan view)")
        .default_pos(scene.left_top() + egui::vec2(8.0, 8.0))
        .default_width(size.x)
        .max_width(size.x)
        .resizable(false)
        .fade_in(false)
        .show(ctx, |ui| {
            diagram(ui, settings, view, size, actions);
            ui.checkbox(&mut settings.free_body_numbers, "numbers");
        });
}

fn diagram(ui: &mut egui::Ui, settings: &ViewerSettings, view: &LabView, size: egui::Vec2, actions: &mut Actions) {
    let run = &view.session.main;
    let t = view.session.time_s;
    let sample = run.sample_at(t);
    let model = run.models().nearest(sample.fin_fraction);
    let forces = run.forces_at(t);
    let plan = plan_forces(model, &forces, &settings.visible_forces);
    let (response, painter) = ui.allocate_painter(size, egui::Sense::hover());
    let rect = response.rect;
    // Its own clip rectangle: the diagram, which changes every frame, is a primitive of its own.
    let painter = painter.with_clip_rect(rect.intersect(painter.clip_rect()));
    ui.ctx().data_mut(|d| d.insert_temp(diagram_id(), rect));
    painter.rect_filled(rect, 4.0, egui::Color32::from_rgb(8, 22, 34));
    let layout = PlanLayout::for_model(model, &plan, [rect.min.x, rect.min.y, rect.width(), rect.height()]);
    let pos = |p: [f32; 2]| egui::pos2(p[0], p[1]);
    let mut labels = Labels::new(rect);
    draw_hull_and_marks(&painter, &layout, model, view, sample.fin_fraction, &mut labels);
    let cursor = response.hover_pos();
    let mut hovered = None;
    for (i, f) in plan.iter().enumerate() {
        let highlight = view.hovered == Some(f.family);
        let dim = view.hovered.is_some() && !highlight;
        let base = color32(family_color(f.family));
        let color = if dim { base.gamma_multiply(0.3) } else { base };
        let width = if highlight { 3.5 } else { 2.0 };
        let (tail, head) = layout.arrow_px(f);
        let (tail, head) = (pos(tail), pos(head));
        if (head - tail).length() > 1.0 {
            painter.arrow(tail, head - tail, egui::Stroke::new(width, color));
        }
        if let Some(arc) = draw_moment_arc(&painter, tail, layout.arc_rad(f), i, width, color) {
            labels.avoid(arc);
        }
        let magnitude = f.force_n[0].hypot(f.force_n[1]);
        if settings.free_body_numbers && (highlight || view.hovered.is_none() && magnitude > 0.5) {
            labels.add(
                head + egui::vec2(3.0, -3.0),
                egui::Align2::LEFT_BOTTOM,
                format!("{} N, N {} N·m", fixed(magnitude, 1), signed(f.yaw_moment_n_m, 1)),
                10.0,
                color,
            );
        }
        if let Some(c) = cursor {
            let d = distance_to_segment(c, tail, head).min((c - tail).length());
            if d < 6.0 {
                hovered = Some(f.family);
            }
        }
    }
    labels.paint(&painter);
    if hovered.is_some() {
        actions.hovered = hovered;
    }
    match view.hovered {
        Some(family) => {
            ui.label(egui::RichText::new(format!("{}: {}", family.label(), family.explanation())).small());
        }
        None => {
            ui.label(egui::RichText::new("x forward: right, y starboard: down; arcs: yaw moments (clockwise = bow to starboard). Hover an arrow.").small().weak());
        }
    }
}

/// The hull's outline (its widest diameter), the CG and the neutral point of the configuration shown (from the
/// linearisation at the fin's erected fraction `fin_fraction`), with their labels.
fn draw_hull_and_marks(
    painter: &egui::Painter,
    layout: &PlanLayout,
    model: &Model,
    view: &LabView,
    fin_fraction: f64,
    labels: &mut Labels,
) {
    let pos = |p: [f32; 2]| egui::pos2(p[0], p[1]);
    // The hull outline (its widest diameter) and the CG.
    let radius = 0.5 * model.vehicle.hull.diameter_m;
    let stations = &model.vehicle.stations;
    let (a, b) = (
        layout.point_px([stations.tail_end_x_m, -radius]),
        layout.point_px([stations.nose_tip_x_m, radius]),
    );
    painter.rect_stroke(
        egui::Rect::from_two_pos(pos(a), pos(b)),
        egui::CornerRadius::same(12),
        egui::Stroke::new(1.5, egui::Color32::from_rgb(230, 190, 60)),
        egui::StrokeKind::Middle,
    );
    painter.circle_filled(pos(layout.origin_px), 3.0, egui::Color32::WHITE);
    // The labels are placed last, each moved clear of those before it, so that no two overlap.
    labels.add(
        pos(layout.origin_px) + egui::vec2(4.0, 12.0),
        egui::Align2::LEFT_TOP,
        "CG".into(),
        11.0,
        egui::Color32::WHITE,
    );
    // The neutral point of the configuration shown, from the linearisation.
    if let Ok(s) = view.session.stability.current(fin_fraction) {
        let np = layout.point_px([s.horizontal.neutral_point_x_m, 0.0]);
        painter.line_segment(
            [pos(np) + egui::vec2(0.0, -18.0), pos(np) + egui::vec2(0.0, 18.0)],
            egui::Stroke::new(1.5, egui::Color32::LIGHT_GREEN),
        );
        labels.add(
            pos(np) + egui::vec2(2.0, -30.0),
            egui::Align2::LEFT_TOP,
            "neutral point".into(),
            10.0,
            egui::Color32::LIGHT_GREEN,
        );
    }
}

/// A yaw moment's arc round its point of application `tail` (clockwise on the screen = bow to starboard), `sweep`
/// (rad) long, the `i`-th family's radius; returns the arc's bounding rectangle where one is drawn.
fn draw_moment_arc(
    painter: &egui::Painter,
    tail: egui::Pos2,
    sweep: f32,
    i: usize,
    width: f32,
    color: egui::Color32,
) -> Option<egui::Rect> {
    if sweep.abs() > 0.05 {
        let r = 10.0 + 3.0 * i as f32;
        let n = 24;
        let arc: Vec<egui::Pos2> = (0..=n)
            .map(|k| {
                let a = -std::f32::consts::FRAC_PI_2 + sweep * k as f32 / n as f32;
                tail + r * egui::vec2(a.cos(), a.sin())
            })
            .collect();
        let end = *arc.last().expect("points");
        let bounds = egui::Rect::from_points(&arc).expand(2.5);
        painter.add(egui::Shape::line(arc, egui::Stroke::new(width * 0.7, color)));
        painter.circle_filled(end, 2.5, color);
        return Some(bounds);
    }
    None
}

/// The diagram's text labels, each placed where it overlaps neither those before it nor the moment arcs (moved up
/// or down by a line at a time, within the diagram).
struct Labels {
    bounds: egui::Rect,
    wanted: Vec<(egui::Pos2, egui::Align2, String, f32, egui::Color32)>,
    obstacles: Vec<egui::Rect>,
}

impl Labels {
    fn new(bounds: egui::Rect) -> Self {
        Self {
            bounds,
            wanted: Vec::new(),
            obstacles: Vec::new(),
        }
    }

    /// A drawing no label may cover (a moment's arc).
    fn avoid(&mut self, rect: egui::Rect) {
        self.obstacles.push(rect);
    }

    /// A label anchored at `at` by `align`, in a proportional font of `size` points.
    fn add(&mut self, at: egui::Pos2, align: egui::Align2, text: String, size: f32, color: egui::Color32) {
        self.wanted.push((at, align, text, size, color));
    }

    /// Paints them, in the order added, each at the nearest free place; their rectangles are kept in the context's
    /// memory for tests ([`label_rects`]).
    fn paint(self, painter: &egui::Painter) {
        let mut placed: Vec<egui::Rect> = self.obstacles.clone();
        for (at, align, text, size, color) in self.wanted {
            let galley = painter.layout_no_wrap(text, egui::FontId::proportional(size), color);
            let first = align.anchor_size(at, galley.size());
            let step = galley.size().y + 1.0;
            // Up and down first, then beside: a crowded diagram (the waves' two families more) still finds room.
            let across = galley.size().x + 4.0;
            let rect = [0.0, -across, across]
                .into_iter()
                .flat_map(|dx| (0..24).map(move |k| (dx, k)))
                .map(|(dx, k)| {
                    let shift = if k % 2 == 0 { k / 2 } else { -(k + 1) / 2 } as f32 * step;
                    let r = first.translate(egui::vec2(dx, shift));
                    // Kept inside the diagram.
                    let dx = (self.bounds.min.x - r.min.x).max(0.0) + (self.bounds.max.x - r.max.x).min(0.0);
                    let dy = (self.bounds.min.y - r.min.y).max(0.0) + (self.bounds.max.y - r.max.y).min(0.0);
                    r.translate(egui::vec2(dx, dy))
                })
                .find(|r| placed.iter().all(|p| !p.intersects(*r)))
                .unwrap_or(first);
            placed.push(rect);
            painter.galley(rect.min, galley, color);
        }
        let labels = placed.split_off(self.obstacles.len());
        painter
            .ctx()
            .data_mut(|d| d.insert_temp(labels_id(), (labels, self.obstacles)));
    }
}

fn labels_id() -> egui::Id {
    egui::Id::unique("free-body labels")
}

/// The free-body diagram's label rectangles and its moment arcs' bounding rectangles as painted last (points).
pub fn label_rects(ctx: &egui::Context) -> (Vec<egui::Rect>, Vec<egui::Rect>) {
    ctx.data(|d| d.get_temp(labels_id())).unwrap_or_default()
}

fn distance_to_segment(p: egui::Pos2, a: egui::Pos2, b: egui::Pos2) -> f32 {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_sq().max(1e-6)).clamp(0.0, 1.0);
    (a + t * ab - p).length()
}
