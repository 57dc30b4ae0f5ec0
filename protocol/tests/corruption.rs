//! Every way a frame can be wrong, each asserting the exact error the decoder reports, and that
//! the decoder is back in sync for the next frame.

mod common;

use tether_protocol::{
    Body, Decoder, DeviceDecoder, Envelope, ErrorCode, FrameError, HostDecoder, MAX_DECODED,
    MAX_FRAME, MAX_REQUEST_DECODED, crc16, decode, encode, encode_raw,
};

/// `Envelope { seq: 7, body: Ping { host_time_us: 300 } }`, the worked example of `frame`.
const PING_300: [u8; 8] = [0x07, 0x07, 0x02, 0xac, 0x02, 0xf5, 0xc4, 0x00];
/// `Envelope { seq: 1, body: Ping { host_time_us: 0 } }`: a payload with a zero in it.
const PING_0: [u8; 7] = [0x03, 0x01, 0x02, 0x03, 0x5f, 0x50, 0x00];

fn ping_300() -> Envelope {
    Envelope {
        seq: 7,
        body: Body::Ping { host_time_us: 300 },
    }
}

/// Every result `decoder` yields for `bytes`, fed one byte at a time.
fn decode_each<const N: usize>(
    decoder: &mut Decoder<N>,
    bytes: &[u8],
) -> Vec<Result<Envelope, FrameError>> {
    bytes
        .iter()
        .filter_map(|&b| decoder.push_envelope(b))
        .collect()
}

/// Every result a fresh host decoder yields for `bytes`.
fn results(bytes: &[u8]) -> Vec<Result<Envelope, FrameError>> {
    decode_each(&mut HostDecoder::new(), bytes)
}

/// `bad` yields exactly `want`, and a good frame after it still decodes.
fn assert_rejected(bad: &[u8], want: FrameError) {
    let mut stream = bad.to_vec();
    stream.extend_from_slice(&PING_300);
    assert_eq!(
        results(&stream),
        vec![Err(want), Ok(ping_300())],
        "stream {bad:02x?}"
    );
}

fn raw_frame(payload: &[u8]) -> Vec<u8> {
    let mut out = [0u8; 300];
    let n = encode_raw(payload, &mut out).expect("fits");
    out[..n].to_vec()
}

#[test]
fn the_good_frame_decodes() {
    assert_eq!(results(&PING_300), vec![Ok(ping_300())]);
    assert_eq!(
        decode(&PING_0),
        Ok(Envelope {
            seq: 1,
            body: Body::Ping { host_time_us: 0 }
        })
    );
}

#[test]
fn flipped_bit_in_payload_is_a_crc_mismatch() {
    let mut bad = PING_300;
    bad[3] ^= 0x01; // 0xac -> 0xad
    let computed = crc16(&[0x07, 0x02, 0xad, 0x02]);
    assert_rejected(
        &bad,
        FrameError::Crc {
            computed,
            received: 0xc4f5,
        },
    );
}

#[test]
fn flipped_bit_in_crc_is_a_crc_mismatch() {
    let mut bad = PING_300;
    bad[6] ^= 0x80; // CRC high byte 0xc4 -> 0x44
    assert_rejected(
        &bad,
        FrameError::Crc {
            computed: 0xc4f5,
            received: 0x44f5,
        },
    );
}

#[test]
fn flipped_bit_in_a_cobs_code_is_a_cobs_error() {
    let mut bad = PING_300;
    bad[0] ^= 0x01; // code 7 -> 6: the CRC's high byte 0xc4 is read as a code pointing far ahead
    assert_rejected(&bad, FrameError::Cobs);
}

#[test]
fn flipped_bit_in_a_zero_containing_frame_is_a_crc_mismatch() {
    let mut bad = PING_0;
    bad[5] ^= 0x01; // CRC high byte 0x50 -> 0x51
    assert_rejected(
        &bad,
        FrameError::Crc {
            computed: 0x505f,
            received: 0x515f,
        },
    );
}

#[test]
fn a_changed_cobs_code_in_a_zero_containing_frame_is_a_cobs_error() {
    // PING_0's second code 0x03 -> 0x02: a block of one byte, then 0x50 read as a code.
    let mut bad = PING_0;
    bad[3] = 0x02;
    assert_rejected(&bad, FrameError::Cobs);
}

#[test]
fn truncated_block_is_a_cobs_error() {
    // The last data byte lost: the block still wants one byte when the delimiter comes.
    assert_rejected(
        &[0x07, 0x07, 0x02, 0xac, 0x02, 0xf5, 0x00],
        FrameError::Cobs,
    );
    // The first byte (the code) lost: 0x07 is taken as the code, one byte short.
    assert_rejected(&PING_300[1..], FrameError::Cobs);
}

#[test]
fn truncated_at_a_block_boundary_is_a_crc_mismatch() {
    // PING_0 cut after its first block: decodes to 01 02, read as a CRC of an empty payload.
    assert_rejected(
        &[0x03, 0x01, 0x02, 0x00],
        FrameError::Crc {
            computed: 0xffff,
            received: 0x0201,
        },
    );
}

#[test]
fn truncated_below_a_crc_is_too_short() {
    assert_rejected(&[0x01, 0x00], FrameError::TooShort { len: 0 });
    assert_rejected(&[0x02, 0x07, 0x00], FrameError::TooShort { len: 1 });
}

#[test]
fn truncated_before_the_delimiter_yields_nothing_yet() {
    let mut decoder = HostDecoder::new();
    let mut rest = &PING_300[..PING_300.len() - 1];
    assert_eq!(decoder.feed_envelope(&mut rest), None);
    assert!(rest.is_empty());
    assert_eq!(
        decode(&PING_300[..PING_300.len() - 1]),
        Err(FrameError::Truncated)
    );
    // ...and the delimiter completes it.
    assert_eq!(decoder.push_envelope(0x00), Some(Ok(ping_300())));
}

#[test]
fn extra_byte_before_the_delimiter_is_a_cobs_error() {
    // The extra byte is read as a new block's code, pointing past the end.
    assert_rejected(
        &[0x07, 0x07, 0x02, 0xac, 0x02, 0xf5, 0xc4, 0x55, 0x00],
        FrameError::Cobs,
    );
}

#[test]
fn extra_byte_inside_a_block_is_a_crc_mismatch() {
    // Code adjusted to take the byte in: 07 02 ac 02 f5 | c4 55 as the CRC.
    let bad = [0x08, 0x07, 0x02, 0xac, 0x02, 0xf5, 0xc4, 0x55, 0x00];
    let computed = crc16(&[0x07, 0x02, 0xac, 0x02, 0xf5]);
    assert_rejected(
        &bad,
        FrameError::Crc {
            computed,
            received: 0x55c4,
        },
    );
}

#[test]
fn extra_byte_after_the_delimiter_is_trailing_for_one_shot_decode() {
    let mut bad = PING_300.to_vec();
    bad.push(0x42);
    assert_eq!(decode(&bad), Err(FrameError::TrailingBytes));
}

#[test]
fn extra_payload_byte_with_a_valid_crc_is_undecodable() {
    assert_rejected(
        &raw_frame(&[0x07, 0x02, 0xac, 0x02, 0x00]),
        FrameError::Undecodable,
    );
}

#[test]
fn bad_cobs_code_pointing_past_the_end_is_a_cobs_error() {
    assert_rejected(&[0xff, 0x01, 0x02, 0x00], FrameError::Cobs);
    assert_rejected(&[0x05, 0x00], FrameError::Cobs);
}

#[test]
fn oversize_frame_is_reported_once_at_the_first_byte_too_many() {
    // MAX_DECODED + 1 non-zero decoded bytes: a 0xFF code and 254 data bytes.
    let mut bad = vec![0xff];
    bad.extend(std::iter::repeat_n(0x11, 254));
    bad.push(0x00);
    let mut decoder = HostDecoder::new();
    let mut yielded = Vec::new();
    for (i, &b) in bad.iter().enumerate() {
        if let Some(r) = decoder.push(b) {
            yielded.push((i, r.map(|p| p.to_vec())));
        }
    }
    // byte 0 is the code, bytes 1..=MAX_DECODED fill the buffer, the next one overflows.
    assert_eq!(
        yielded,
        vec![(
            MAX_DECODED + 1,
            Err(FrameError::Oversize {
                capacity: MAX_DECODED
            })
        )]
    );
    assert_rejected(
        &bad,
        FrameError::Oversize {
            capacity: MAX_DECODED,
        },
    );
}

#[test]
fn oversize_also_when_the_overflow_is_an_implied_zero() {
    // Empty blocks only: each code after the first writes the previous block's zero, so
    // MAX_DECODED + 2 codes write one zero more than the buffer holds.
    let mut bad = vec![0x01; MAX_DECODED + 2];
    bad.push(0x00);
    let mut fits = vec![0x01; MAX_DECODED + 1];
    fits.push(0x00);
    assert!(matches!(results(&fits)[..], [Err(FrameError::Crc { .. })]));
    assert_rejected(
        &bad,
        FrameError::Oversize {
            capacity: MAX_DECODED,
        },
    );
}

#[test]
fn a_device_decoder_rejects_a_reply_sized_frame_as_oversize() {
    let mut out = [0u8; MAX_FRAME];
    let (_, big) = common::golden_cases()
        .into_iter()
        .find(|(name, _)| *name == "capability_reply_max")
        .expect("case exists");
    let n = encode(&big, &mut out).expect("encodes");
    let mut decoder = DeviceDecoder::new();
    let got = decode_each(&mut decoder, &out[..n]);
    assert_eq!(
        got,
        vec![Err(FrameError::Oversize {
            capacity: MAX_REQUEST_DECODED
        })]
    );
    let got = decode_each(&mut decoder, &PING_300);
    assert_eq!(got, vec![Ok(ping_300())]);
}

#[test]
fn empty_frame_is_reported_for_each_stray_delimiter() {
    assert_eq!(results(&[0x00]), vec![Err(FrameError::Empty)]);
    assert_rejected(&[0x00], FrameError::Empty);
    let mut stream = vec![0x00, 0x00];
    stream.extend_from_slice(&PING_300);
    assert_eq!(
        results(&stream),
        vec![
            Err(FrameError::Empty),
            Err(FrameError::Empty),
            Ok(ping_300())
        ]
    );
    assert_eq!(decode(&[0x00]), Err(FrameError::Empty));
    assert_eq!(decode(&[]), Err(FrameError::Truncated));
}

#[test]
fn unknown_variant_index_is_unknown_message() {
    assert_rejected(
        &raw_frame(&[0x05, 33]),
        FrameError::UnknownMessage { index: 33 },
    );
    assert_rejected(
        &raw_frame(&[0x05, 0x80, 0x01]),
        FrameError::UnknownMessage { index: 128 },
    );
    assert_rejected(
        &raw_frame(&[0x05, 0xff, 0xff, 0xff, 0xff, 0x0f]),
        FrameError::UnknownMessage { index: u32::MAX },
    );
    // Past u32 too (firmware/lib's tether_rd_index reads it the same way).
    assert_rejected(
        &raw_frame(&[0x05, 0xa5, 0xd0, 0xdf, 0x84, 0x50]),
        FrameError::UnknownMessage { index: u32::MAX },
    );
}

#[test]
fn malformed_fields_are_undecodable() {
    let cases: &[(&str, &[u8])] = &[
        ("no payload", &[]),
        ("no variant index", &[0x05]),
        (
            "varint index never ends",
            &[0x05, 0x80, 0x80, 0x80, 0x80, 0x80],
        ),
        ("bool of 2", &[0x05, 7, 13, 2]),
        ("field cut short", &[0x05, 2, 0x80]),
        ("pin mode 6", &[0x05, 6, 13, 6]),
        ("error code 6", &[0x05, 5, 6]),
        ("servo value variant 2", &[0x05, 18, 9, 2, 0]),
        (
            "capability list over 40",
            [&[0x05u8, 20, 41][..], &[1u8; 41][..]].concat().leak(),
        ),
        (
            "firmware name over 12",
            &[
                0x05, 1, 1, 13, b'a', b'a', b'a', b'a', b'a', b'a', b'a', b'a', b'a', b'a', b'a',
                b'a', b'a', 0, 1, 0, 0, 1, 1, 1, 1, 1, 1,
            ],
        ),
        (
            "firmware name not UTF-8",
            &[0x05, 1, 1, 1, 0xff, 0, 1, 0, 0, 1, 1, 1, 1, 1, 1],
        ),
        ("u16 over 65535", &[0x05, 16, 0xff, 0xff, 0x04]),
    ];
    for (what, payload) in cases {
        let frame = raw_frame(payload);
        let mut stream = frame.clone();
        stream.extend_from_slice(&PING_300);
        assert_eq!(
            results(&stream),
            vec![Err(FrameError::Undecodable), Ok(ping_300())],
            "{what}"
        );
    }
}

#[test]
fn raw_api_passes_the_payload_without_judging_it() {
    let mut decoder = HostDecoder::new();
    let frame = raw_frame(&[0x05, 0x80, 0x01]);
    let mut rest = frame.as_slice();
    assert_eq!(decoder.feed(&mut rest), Some(Ok(&[0x05u8, 0x80, 0x01][..])));
    assert!(rest.is_empty());
    let empty = raw_frame(&[]);
    let mut rest = empty.as_slice();
    assert_eq!(decoder.feed(&mut rest), Some(Ok(&[][..])));
}

#[test]
fn garbage_without_delimiter_is_dropped_up_to_the_next_zero() {
    // Garbage longer than the buffer: one Oversize, then silence until the 0x00.
    let garbage: Vec<u8> = (0..500u32).map(|i| (i * 37 % 255 + 1) as u8).collect();
    let mut stream = garbage.clone();
    stream.push(0x00);
    stream.extend_from_slice(&PING_300);
    let got = results(&stream);
    assert_eq!(got.len(), 2, "{got:?}");
    assert!(
        matches!(got[0], Err(FrameError::Oversize { .. })),
        "{got:?}"
    );
    assert_eq!(got[1], Ok(ping_300()));
    // Short garbage: one error at its 0x00, then the frame.
    assert_rejected(&[0x13, 0x37, 0x00], FrameError::Cobs);
}

#[test]
fn reset_forgets_a_partial_frame() {
    let mut decoder = HostDecoder::new();
    for &b in &PING_300[..4] {
        assert_eq!(decoder.push(b), None);
    }
    decoder.reset();
    let got = decode_each(&mut decoder, &PING_300);
    assert_eq!(got, vec![Ok(ping_300())]);
}

#[test]
fn each_error_maps_to_the_device_reply_code() {
    assert_eq!(
        FrameError::Crc {
            computed: 0,
            received: 1
        }
        .code(),
        Some(ErrorCode::BadCrc)
    );
    assert_eq!(
        FrameError::Oversize { capacity: 1 }.code(),
        Some(ErrorCode::TooLong)
    );
    assert_eq!(
        FrameError::UnknownMessage { index: 99 }.code(),
        Some(ErrorCode::UnknownMessage)
    );
    assert_eq!(FrameError::Cobs.code(), Some(ErrorCode::Undecodable));
    assert_eq!(
        FrameError::TooShort { len: 1 }.code(),
        Some(ErrorCode::Undecodable)
    );
    assert_eq!(FrameError::Undecodable.code(), Some(ErrorCode::Undecodable));
    assert_eq!(FrameError::Empty.code(), None);
}

#[test]
fn encode_into_a_short_buffer_is_an_error_not_a_panic() {
    for cap in 0..PING_300.len() {
        let mut out = vec![0u8; cap];
        assert!(
            matches!(
                encode(&ping_300(), &mut out),
                Err(tether_protocol::EncodeError::BufferTooSmall { capacity, .. }) if capacity == cap
            ),
            "capacity {cap}"
        );
    }
    let mut out = [0u8; PING_300.len()];
    assert_eq!(encode(&ping_300(), &mut out), Ok(PING_300.len()));
    assert_eq!(out, PING_300);
}

/// Encoders write the shortest varint; postcard (and so the Rust decoder) also accepts overlong
/// ones, as the `message` docs say. Pinned here so a postcard upgrade that changes it is noticed.
#[test]
fn overlong_varints_are_accepted() {
    let ping_0 = Envelope {
        seq: 5,
        body: Body::Ping { host_time_us: 0 },
    };
    assert_eq!(
        tether_protocol::decode_payload(&[0x05, 2, 0x80, 0x00]),
        Ok(ping_0.clone())
    );
    assert_eq!(
        tether_protocol::decode_payload(&[0x05, 0x82, 0x00, 0x00]),
        Ok(ping_0)
    );
}
