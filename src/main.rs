use bevy as _; use bevy_egui as _; use egui_plot as _; use rerun as _; use candle_core as _; use candle_nn as _; use candle_transformers as _; use tokenizers as _; use parry3d as _; use nalgebra as _;
fn main() {}
