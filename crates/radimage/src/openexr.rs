//! OpenEXR float RGB (through the `exr` crate): 32-bit float channels R, G,
//! B, losslessly compressed (ZIP), so every value of the picture is kept to
//! the last bit, which RGBE does not. The header's exposure goes in the
//! EXR `exposure` attribute, the view and commands in `comments`.

use crate::{check, EncodeError, Error, Header, Image};
use exr::image::Layer;
use exr::prelude::{
    read, Encoding, LayerAttributes, ReadChannels, ReadLayers, SpecificChannels, Text, Vec2,
    WritableImage,
};
use std::io::Cursor;

/// The bytes of an OpenEXR file holding the picture.
pub fn encode(img: &crate::Image, h: &Header) -> Result<Vec<u8>, Error> {
    check(img)?;
    let w = img.width;
    let pixels = &img.pixels;
    let channels = SpecificChannels::rgb(|p: Vec2<usize>| {
        let c = pixels[p.y() * w + p.x()];
        (c[0], c[1], c[2])
    });
    let mut attrs = LayerAttributes::named("rgb");
    attrs.exposure = h.exposure.map(|e| e as f32);
    if let Some(s) = &h.software {
        attrs.software_name = Some(Text::from(s.as_str()));
    }
    let mut comments: Vec<String> = h.commands.clone();
    if let Some(v) = &h.view {
        comments.push(format!("VIEW= {v}"));
    }
    if !comments.is_empty() {
        // Text must be Latin-1: anything else is replaced, never refused.
        let c: String = comments
            .join("\n")
            .chars()
            .map(|ch| if (ch as u32) < 256 { ch } else { '?' })
            .collect();
        attrs.comments = Some(Text::from(c.as_str()));
    }
    let layer = Layer::new(
        (img.width, img.height),
        attrs,
        Encoding::SMALL_LOSSLESS,
        channels,
    );
    let mut image = exr::image::Image::from_layer(layer);
    image.attributes.pixel_aspect = h.pixel_aspect.unwrap_or(1.0) as f32;
    let mut out = Cursor::new(Vec::new());
    image
        .write()
        .non_parallel()
        .to_buffered(&mut out)
        .map_err(|e| Error::Encode(EncodeError::Exr(e.to_string())))?;
    Ok(out.into_inner())
}

/// The first RGB layer of an OpenEXR file (missing channels read as 0).
pub fn decode(bytes: &[u8]) -> Result<Image, Error> {
    let img = read()
        .no_deep_data()
        .largest_resolution_level()
        .rgb_channels(
            |res, _| crate::Image::new(res.width(), res.height()),
            |im: &mut crate::Image, p: Vec2<usize>, (r, g, b): (f32, f32, f32)| {
                im.set(p.x(), p.y(), [r, g, b])
            },
        )
        .first_valid_layer()
        .all_attributes()
        .non_parallel()
        .from_buffered(Cursor::new(bytes))
        .map_err(|e| Error::Encode(EncodeError::Exr(e.to_string())))?;
    Ok(img.layer_data.channel_data.pixels)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn float_rgb_round_trips_exactly() {
        let mut img = crate::Image::new(5, 3);
        for (i, p) in img.pixels.iter_mut().enumerate() {
            *p = [i as f32 * 0.1, 1e-7 * i as f32, 12345.678];
        }
        let h = Header {
            exposure: Some(0.5),
            view: Some("-vtv -vp 1 2 3".into()),
            ..Header::default()
        };
        let bytes = encode(&img, &h).unwrap();
        assert_eq!(&bytes[..4], &[0x76, 0x2f, 0x31, 0x01]); // OpenEXR magic
        let back = decode(&bytes).unwrap();
        assert_eq!(back, img);
    }
}
