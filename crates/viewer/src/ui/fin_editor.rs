//! The fin editor's window: the hull's side view (bow to the right, up up) with the tail fins, the dorsal fin and,
//! where the vehicle has it, the anal fin below; drag the fin along the hull, its tip edge for span and sweep, a
//! corner for a chord (`dorsal_lab::lab::fin_editor`). The run, the prediction and the stability window follow.

use dorsal_core::format::fixed;
use dorsal_core::model::forces::Family;
use dorsal_lab::lab::fin_editor::{FinShape, Handle};
use dorsal_outputs::style::family_color;

use super::settings::ViewerSettings;
use super::view::{color32, Actions, LabView};

/// The window's width (points).
const WIDTH: f32 = 520.0;
/// How near the pointer must be to a handle to take it (points).
const GRAB_RADIUS: f32 = 9.0;

/// Where the editor drew its handles last (points), with which fin each belongs to (+1 the dorsal fin, −1 the
/// anal fin below), kept in the context's memory for tests and tools.
pub fn handle_positions(ctx: &egui::Context) -> Vec<(Handle, f64, egui::Pos2)> {
    ctx.data(|d| d.get_temp(handles_id())).unwrap_or_default()
}

fn handles_id() -> egui::Id {
    egui::Id::unique("fin editor handles")
}

/// The window, at the bottom left of the scene.
pub fn window(
    ctx: &egui::Context,
    settings: &mut ViewerSettings,
    view: &LabView,
    scene: egui::Rect,
    actions: &mut Actions,
) {
    let mut open = settings.show_fin_editor;
    egui::Window::new("Fin on the hull (side view)")
        .open(&mut open)
        .default_pos(scene.left_bottom() + egui::vec2(8.0, -300.0))
        .default_width(WIDTH)
        .fade_in(false)
        .show(ctx, |ui| editor(ui, settings, view, actions));
    settings.show_fin_editor = open;
}

/// The shape the settings give the dorsal fin.
fn shape_of(settings: &ViewerSettings) -> FinShape {
    FinShape {
        x_m: settings.dorsal_x_m,
        area_m2: settings.dorsal_area_m2,
        span_m: settings.dorsal_span_m,
        taper: settings.dorsal_taper,
        sweep_deg: settings.dorsal_sweep_deg,
    }
}

/// The side view's mapping of body x (m) and height above the axis (m, up) to points.
struct SideView {
    rect: egui::Rect,
    centre_x_m: f64,
    points_per_m: f32,
}

impl SideView {
    fn at(&self, x_m: f64, up_m: f64) -> egui::Pos2 {
        let c = self.rect.center();
        egui::pos2(
            c.x + ((x_m - self.centre_x_m) as f32) * self.points_per_m,
            c.y - (up_m as f32) * self.points_per_m,
        )
    }
}

fn editor(ui: &mut egui::Ui, settings: &mut ViewerSettings, view: &LabView, actions: &mut Actions) {
    let vehicle = view.session.main.vehicle();
    let (hull, stations) = (&vehicle.hull, &vehicle.stations);
    let (aft, fwd) = (stations.tail_end_x_m, stations.nose_tip_x_m);
    let reach = hull.max_radius_m() + dorsal_lab::lab::fin_editor::SPAN_BOUNDS_M.1 + 0.01;
    let width = ui.available_width().max(240.0);
    let points_per_m = width / (1.04 * (fwd - aft)) as f32;
    let size = egui::vec2(width, 2.0 * reach as f32 * points_per_m);
    let (rect, response) = ui.allocate_exact_size(size, egui::Sense::click_and_drag());
    let side = SideView {
        rect,
        centre_x_m: 0.5 * (aft + fwd),
        points_per_m,
    };
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 4.0, egui::Color32::from_rgb(8, 22, 34));
    // The hull's profile, above and below the axis.
    let n = 120;
    let profile: Vec<(f64, f64)> = (0..=n)
        .map(|i| {
            let x = aft + (fwd - aft) * i as f64 / n as f64;
            (x, hull.radius_m(x))
        })
        .collect();
    let mut outline: Vec<egui::Pos2> = profile.iter().map(|&(x, r)| side.at(x, r)).collect();
    outline.extend(profile.iter().rev().map(|&(x, r)| side.at(x, -r)));
    let hull_colour = egui::Color32::from_rgb(120, 140, 160);
    painter.add(egui::Shape::closed_line(outline, egui::Stroke::new(1.5, hull_colour)));
    // The upper and lower rudder fins, for where the anal fin may go.
    let r = &vehicle.rudder;
    let half = 0.5 * r.area_m2 / r.span_m;
    for sign in [1.0, -1.0] {
        let root = hull.radius_m(r.x_m);
        let corners = [
            side.at(r.x_m - half, sign * root),
            side.at(r.x_m + half, sign * root),
            side.at(r.x_m + half, sign * (root + r.span_m)),
            side.at(r.x_m - half, sign * (root + r.span_m)),
        ];
        painter.add(egui::Shape::closed_line(
            corners.to_vec(),
            egui::Stroke::new(1.0, hull_colour),
        ));
    }
    // The dorsal fin (and the anal fin mirrored below it where the lab's pair is on).
    let shape = shape_of(settings);
    let root_r = hull.radius_m(shape.x_m);
    let fins: Vec<(Family, f64)> = std::iter::once((Family::DorsalFin, 1.0))
        .chain(settings.ventral_pair.then_some((Family::VentralFin, -1.0)))
        .collect();
    let fin_points = |shape: &FinShape, sign: f64| -> Vec<egui::Pos2> {
        shape
            .outline()
            .iter()
            .map(|&(x, h)| side.at(x, sign * (if h == 0.0 { hull.radius_m(x) } else { root_r + h })))
            .collect()
    };
    let handle_pos = |handle: Handle, sign: f64| {
        let (x, h) = shape.handle_at(handle);
        let up = if h == 0.0 { hull.radius_m(x) } else { root_r + h };
        side.at(x, sign * up)
    };
    for &(family, sign) in &fins {
        let colour = color32(family_color(family));
        let fill = if settings.dorsal_deployed {
            colour.gamma_multiply(0.45)
        } else {
            egui::Color32::TRANSPARENT
        };
        painter.add(egui::Shape::convex_polygon(
            fin_points(&shape, sign),
            fill,
            egui::Stroke::new(1.5, colour),
        ));
    }
    // The handles: the corners, the tip's middle; the fin's body is its inside.
    let grabbed_id = egui::Id::unique("fin editor handle");
    let pointer = response.interact_pointer_pos().or(response.hover_pos());
    let under = |p: egui::Pos2| -> Option<(Handle, f64)> {
        for &(_, sign) in &fins {
            for handle in Handle::ALL {
                if handle != Handle::Body && handle_pos(handle, sign).distance(p) <= GRAB_RADIUS {
                    return Some((handle, sign));
                }
            }
            let polygon = fin_points(&shape, sign);
            if inside(&polygon, p) {
                return Some((Handle::Body, sign));
            }
        }
        None
    };
    let mut drawn = Vec::new();
    for &(family, sign) in &fins {
        let colour = color32(family_color(family));
        for handle in Handle::ALL.into_iter().filter(|h| *h != Handle::Body) {
            painter.circle_filled(handle_pos(handle, sign), 3.5, colour);
            drawn.push((handle, sign, handle_pos(handle, sign)));
        }
        drawn.push((Handle::Body, sign, handle_pos(Handle::Body, sign)));
    }
    ui.ctx().data_mut(|d| d.insert_temp(handles_id(), drawn));
    if response.drag_started() {
        // What was under the pointer where the button went down (the drag starts a few points later).
        let origin = ui.input(|i| i.pointer.press_origin()).or(pointer);
        let grabbed = origin.and_then(under);
        ui.ctx().data_mut(|d| d.insert_temp(grabbed_id, grabbed));
    }
    let grabbed: Option<(Handle, f64)> = ui.ctx().data(|d| d.get_temp(grabbed_id)).flatten();
    if response.dragged() {
        if let Some((handle, sign)) = grabbed {
            let delta = response.drag_delta();
            let dx = f64::from(delta.x / points_per_m);
            let dh = -sign * f64::from(delta.y / points_per_m);
            let moved = shape.dragged(handle, dx, dh);
            if moved != shape {
                settings.dorsal_x_m = moved.x_m;
                settings.dorsal_area_m2 = moved.area_m2;
                settings.dorsal_span_m = moved.span_m;
                settings.dorsal_taper = moved.taper;
                settings.dorsal_sweep_deg = moved.sweep_deg;
                actions.vehicle_changed = true;
            }
        }
    } else if response.drag_stopped() {
        ui.ctx().data_mut(|d| d.remove::<Option<(Handle, f64)>>(grabbed_id));
    }
    let hovered = grabbed.or_else(|| response.hover_pos().and_then(under));
    if let Some((handle, _)) = hovered {
        ui.ctx().set_cursor_icon(match handle {
            Handle::Body => egui::CursorIcon::Grab,
            Handle::Tip => egui::CursorIcon::Move,
            _ => egui::CursorIcon::ResizeHorizontal,
        });
    }
    // The numbers the drag changes and what they make.
    let planform = shape.planform();
    ui.label(format!(
        "x {} m · area {} m² · span {} m · chords {} / {} m · sweep {}°",
        fixed(shape.x_m, 3),
        fixed(shape.area_m2, 4),
        fixed(shape.span_m, 3),
        fixed(planform.root_chord_m, 3),
        fixed(planform.tip_chord_m, 3),
        fixed(shape.sweep_deg, 1)
    ));
    ui.label(format!(
        "aspect ratio 2b²/S {} · lift slope {} /rad",
        fixed(planform.aspect_ratio(), 2),
        fixed(planform.lift_slope_per_rad(vehicle.dorsal_fin.lift_slope_a0), 3)
    ));
    ui.label(
        egui::RichText::new(
            "drag the fin along the hull, its tip edge for span (up) and sweep (aft), a corner for its chord",
        )
        .small()
        .weak(),
    );
    actions.vehicle_changed |= ui
        .checkbox(&mut settings.ventral_pair, "anal fin below, linked (the tuna's pair)")
        .changed();
}

/// Whether `p` lies inside the convex polygon `polygon` (either winding).
fn inside(polygon: &[egui::Pos2], p: egui::Pos2) -> bool {
    let sides: Vec<f32> = (0..polygon.len())
        .map(|i| {
            let (a, b) = (polygon[i], polygon[(i + 1) % polygon.len()]);
            (b - a).x * (p - a).y - (b - a).y * (p - a).x
        })
        .collect();
    sides.iter().all(|&s| s >= 0.0) || sides.iter().all(|&s| s <= 0.0)
}
