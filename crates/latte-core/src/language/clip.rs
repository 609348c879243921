//! CLIP (candle-transformers `clip`, ViT-B/32 configuration by default): image preprocessing,
//! text tokenisation, normalised embeddings and text–image cosine similarity.
//!
//! The real weights (`openai/clip-vit-base-patch32`) come from `latte models fetch` where the hub
//! is reachable; the same code runs on any configuration, which the tests use with a tiny one.

use std::path::Path;

use anyhow::{Context, Result};
use candle_core::{DType, Device, Tensor};
use candle_nn::VarBuilder;
use candle_transformers::models::clip::{self, ClipConfig, ClipModel};
use tokenizers::Tokenizer;

/// CLIP's image normalisation.
pub const MEAN: [f32; 3] = [0.481_454_66, 0.457_827_5, 0.408_210_73];
pub const STD: [f32; 3] = [0.268_629_54, 0.261_302_6, 0.275_777_1];

pub struct Clip {
    model: ClipModel,
    tokenizer: Tokenizer,
    config: ClipConfig,
    device: Device,
}

/// CLIP ViT-B/32 from the models directory when `latte models fetch --clip` installed it.
pub fn load_installed(models_dir: &Path) -> Result<Option<Clip>> {
    let spec = &super::models::CLIP;
    if !super::models::is_present(spec, models_dir) {
        return Ok(None);
    }
    let dir = super::models::model_path(spec, models_dir);
    Clip::load(&dir, ClipConfig::vit_base_patch32()).map(Some)
}

impl Clip {
    /// Loads `model.safetensors` and `tokenizer.json` from `dir` with `config`.
    pub fn load(dir: &Path, config: ClipConfig) -> Result<Self> {
        let device = Device::Cpu;
        let weights = dir.join("model.safetensors");
        // SAFETY: the file is opened read-only and not modified while mapped.
        let vb = unsafe { VarBuilder::from_mmaped_safetensors(&[&weights], DType::F32, &device) }
            .with_context(|| format!("{}: cannot read CLIP weights", weights.display()))?;
        let model =
            ClipModel::new(vb, &config).context("the CLIP weights do not fit the configuration")?;
        let tokenizer = Tokenizer::from_file(dir.join("tokenizer.json"))
            .map_err(|e| anyhow::anyhow!("{}: {e}", dir.join("tokenizer.json").display()))?;
        Ok(Self {
            model,
            tokenizer,
            config,
            device,
        })
    }

    pub fn image_size(&self) -> usize {
        self.config.image_size
    }

    /// Resize the shorter side to the model's input size (bicubic), centre-crop a square,
    /// scale to [0, 1] and normalise with CLIP's mean and std. Returns (3, S, S).
    pub fn preprocess(&self, img: &image::DynamicImage) -> Result<Tensor> {
        preprocess(img, self.config.image_size, &self.device)
    }

    /// Unit-length image embeddings of a batch of preprocessed images.
    pub fn embed_images(&self, images: &[Tensor]) -> Result<Tensor> {
        let batch = Tensor::stack(images, 0)?;
        Ok(clip::div_l2_norm(&self.model.get_image_features(&batch)?)?)
    }

    /// Unit-length text embeddings. Texts are padded with the end-of-text token, whose id is
    /// the highest, as CLIP's text model pools at the argmax id.
    pub fn embed_texts(&self, texts: &[&str]) -> Result<Tensor> {
        let max_len = self.config.text_config.max_position_embeddings;
        let eot = self
            .tokenizer
            .token_to_id("<|endoftext|>")
            .unwrap_or(self.config.text_config.vocab_size as u32 - 1);
        let mut rows = Vec::with_capacity(texts.len());
        for t in texts {
            let enc = self
                .tokenizer
                .encode(*t, true)
                .map_err(|e| anyhow::anyhow!("CLIP tokenizer: {e}"))?;
            let mut ids: Vec<u32> = enc.get_ids().to_vec();
            ids.truncate(max_len);
            ids.resize(max_len, eot);
            rows.push(Tensor::new(ids.as_slice(), &self.device)?);
        }
        let ids = Tensor::stack(&rows, 0)?;
        Ok(clip::div_l2_norm(&self.model.get_text_features(&ids)?)?)
    }

    /// Cosine similarity of each text with each image: (texts, images), values in [−1, 1].
    pub fn similarity(&self, texts: &[&str], images: &[Tensor]) -> Result<Vec<Vec<f32>>> {
        let t = self.embed_texts(texts)?;
        let i = self.embed_images(images)?;
        Ok(t.matmul(&i.t()?)?.to_vec2::<f32>()?)
    }
}

pub fn preprocess(img: &image::DynamicImage, size: usize, device: &Device) -> Result<Tensor> {
    let (w, h) = (img.width().max(1), img.height().max(1));
    let scale = size as f32 / w.min(h) as f32;
    let (nw, nh) = (
        ((w as f32 * scale).round() as u32).max(size as u32),
        ((h as f32 * scale).round() as u32).max(size as u32),
    );
    let resized = img.resize_exact(nw, nh, image::imageops::FilterType::CatmullRom);
    let (x0, y0) = ((nw - size as u32) / 2, (nh - size as u32) / 2);
    let crop = resized.crop_imm(x0, y0, size as u32, size as u32).to_rgb8();
    let mut data = vec![0f32; 3 * size * size];
    for (x, y, p) in crop.enumerate_pixels() {
        for c in 0..3 {
            data[c * size * size + y as usize * size + x as usize] =
                (p[c] as f32 / 255.0 - MEAN[c]) / STD[c];
        }
    }
    Ok(Tensor::from_vec(data, (3, size, size), device)?)
}

/// A small configuration of the same architecture, for tests and tooling.
pub fn tiny_config(vocab_size: usize) -> ClipConfig {
    use candle_transformers::models::clip::text_model::{Activation, ClipTextConfig};
    use candle_transformers::models::clip::vision_model::ClipVisionConfig;
    ClipConfig {
        text_config: ClipTextConfig {
            vocab_size,
            embed_dim: 32,
            activation: Activation::QuickGelu,
            intermediate_size: 64,
            max_position_embeddings: 16,
            pad_with: None,
            num_hidden_layers: 2,
            num_attention_heads: 4,
            projection_dim: 16,
        },
        vision_config: ClipVisionConfig {
            embed_dim: 32,
            activation: Activation::QuickGelu,
            intermediate_size: 64,
            num_hidden_layers: 2,
            num_attention_heads: 4,
            projection_dim: 16,
            num_channels: 3,
            image_size: 32,
            patch_size: 8,
        },
        logit_scale_init_value: 2.6592,
        image_size: 32,
    }
}
