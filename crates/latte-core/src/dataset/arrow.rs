//! Datasets as Arrow IPC files (Feather v2), for tools outside latte: pyarrow, polars, PyTorch
//! data loaders. One row per sample, the interchange format's keys as columns; trajectories are
//! lists of fixed-size `[x, y, z, v]` lists, object poses lists of fixed-size `[x, y, z]`.

use std::path::Path;
use std::sync::Arc;

use anyhow::{Context, Result, bail};
use arrow_array::builder::{FixedSizeListBuilder, Float64Builder, ListBuilder, StringBuilder};
use arrow_array::{
    Array, ArrayRef, FixedSizeListArray, Float64Array, ListArray, RecordBatch, StringArray,
};
use arrow_schema::{DataType, Field, Schema};

use super::Sample;
use crate::trajectory::Waypoint;
use crate::vocab::ChangeType;

/// The first bytes of an Arrow IPC file.
pub const MAGIC: &[u8] = b"ARROW1";

fn fixed(width: i32) -> DataType {
    DataType::FixedSizeList(
        Arc::new(Field::new("item", DataType::Float64, false)),
        width,
    )
}

fn list_of(item: DataType) -> DataType {
    DataType::List(Arc::new(Field::new("item", item, true)))
}

pub fn schema() -> Arc<Schema> {
    Arc::new(Schema::new(vec![
        Field::new("text", DataType::Utf8, false),
        Field::new("change_type", DataType::Utf8, false),
        Field::new("locality_factor", DataType::Float64, false),
        Field::new("obj_names", list_of(DataType::Utf8), false),
        Field::new("obj_poses", list_of(fixed(3)), false),
        Field::new("input_traj", list_of(fixed(4)), false),
        Field::new("output_traj", list_of(fixed(4)), false),
    ]))
}

fn points_builder(width: i32) -> ListBuilder<FixedSizeListBuilder<Float64Builder>> {
    ListBuilder::new(
        FixedSizeListBuilder::new(Float64Builder::new(), width).with_field(Arc::new(Field::new(
            "item",
            DataType::Float64,
            false,
        ))),
    )
}

fn push_points<const N: usize>(
    b: &mut ListBuilder<FixedSizeListBuilder<Float64Builder>>,
    points: impl Iterator<Item = [f64; N]>,
) {
    for p in points {
        b.values().values().append_slice(&p);
        b.values().append(true);
    }
    b.append(true);
}

/// One record batch of samples.
pub fn batch(samples: &[Sample]) -> Result<RecordBatch> {
    let mut text = StringBuilder::new();
    let mut change = StringBuilder::new();
    let mut locality = Float64Builder::new();
    let mut names = ListBuilder::new(StringBuilder::new());
    let mut poses = points_builder(3);
    let mut input = points_builder(4);
    let mut output = points_builder(4);
    for s in samples {
        text.append_value(&s.text);
        change.append_value(s.change_type.name());
        locality.append_value(s.locality_factor);
        for n in &s.obj_names {
            names.values().append_value(n);
        }
        names.append(true);
        push_points(&mut poses, s.obj_poses.iter().copied());
        push_points(&mut input, s.input_traj.iter().map(|w| w.to_array()));
        push_points(&mut output, s.output_traj.iter().map(|w| w.to_array()));
    }
    let columns: Vec<ArrayRef> = vec![
        Arc::new(text.finish()),
        Arc::new(change.finish()),
        Arc::new(locality.finish()),
        Arc::new(names.finish()),
        Arc::new(poses.finish()),
        Arc::new(input.finish()),
        Arc::new(output.finish()),
    ];
    Ok(RecordBatch::try_new(schema(), columns)?)
}

fn column<'a, T: 'static>(b: &'a RecordBatch, name: &str) -> Result<&'a T> {
    b.column_by_name(name)
        .with_context(|| format!("column {name:?} is missing"))?
        .as_any()
        .downcast_ref::<T>()
        .with_context(|| {
            format!(
                "column {name:?} has the wrong type (see `latte dataset generate --format arrow`)"
            )
        })
}

/// The `[f64; N]` points of row `row` of a list-of-fixed-size-list column.
fn points<const N: usize>(list: &ListArray, row: usize) -> Result<Vec<[f64; N]>> {
    let items = list.value(row);
    let fixed = items
        .as_any()
        .downcast_ref::<FixedSizeListArray>()
        .context("points must be fixed-size lists")?;
    if fixed.value_length() as usize != N {
        bail!("points have {} values, expected {N}", fixed.value_length());
    }
    let values = fixed
        .values()
        .as_any()
        .downcast_ref::<Float64Array>()
        .context("point values must be float64")?;
    let start = fixed.offset() * N;
    Ok((0..fixed.len())
        .map(|i| std::array::from_fn(|c| values.value(start + i * N + c)))
        .collect())
}

/// The samples of one record batch.
pub fn samples(b: &RecordBatch) -> Result<Vec<Sample>> {
    let text = column::<StringArray>(b, "text")?;
    let change = column::<StringArray>(b, "change_type")?;
    let locality = column::<Float64Array>(b, "locality_factor")?;
    let names = column::<ListArray>(b, "obj_names")?;
    let poses = column::<ListArray>(b, "obj_poses")?;
    let input = column::<ListArray>(b, "input_traj")?;
    let output = column::<ListArray>(b, "output_traj")?;
    (0..b.num_rows())
        .map(|r| {
            let change_type = ChangeType::ALL
                .into_iter()
                .find(|c| c.name() == change.value(r))
                .with_context(|| {
                    format!(
                        "change_type {:?} is not dist, speed or cartesian",
                        change.value(r)
                    )
                })?;
            let name_list = names.value(r);
            let name_list = name_list
                .as_any()
                .downcast_ref::<StringArray>()
                .context("obj_names must be strings")?;
            Ok(Sample {
                text: text.value(r).to_string(),
                change_type,
                locality_factor: locality.value(r),
                obj_names: (0..name_list.len())
                    .map(|i| name_list.value(i).to_string())
                    .collect(),
                obj_poses: points::<3>(poses, r)?,
                input_traj: points::<4>(input, r)?
                    .into_iter()
                    .map(Waypoint::from_array)
                    .collect(),
                output_traj: points::<4>(output, r)?
                    .into_iter()
                    .map(Waypoint::from_array)
                    .collect(),
            })
        })
        .collect()
}

/// Reads an Arrow IPC dataset; errors name the file and the row.
pub fn read(path: &Path) -> Result<Vec<Sample>> {
    let file = std::fs::File::open(path)
        .with_context(|| format!("cannot open dataset {}", path.display()))?;
    let reader = arrow_ipc::reader::FileReader::try_new(std::io::BufReader::new(file), None)
        .with_context(|| format!("{}: not an Arrow IPC file", path.display()))?;
    let mut out = Vec::new();
    for batch in reader {
        let batch =
            batch.with_context(|| format!("{}: cannot read a record batch", path.display()))?;
        let first = out.len();
        for (i, s) in samples(&batch)
            .with_context(|| format!("{}: rows from {}", path.display(), first + 1))?
            .into_iter()
            .enumerate()
        {
            super::validate_sample(&s)
                .with_context(|| format!("{}: row {}", path.display(), first + i + 1))?;
            out.push(s);
        }
    }
    if out.is_empty() {
        bail!("{}: the dataset has no samples", path.display());
    }
    Ok(out)
}
