//! What every page of the report shares: the stylesheet and the escaping
//! of text put into HTML.

pub(crate) const STYLE: &str = "\
body{font-family:system-ui,sans-serif;margin:0 auto;padding:1.5em 2em;max-width:1320px;color:#222;line-height:1.4}\
h1{margin-bottom:.2em}h2{margin-top:1.6em;border-bottom:1px solid #ddd;padding-bottom:.2em}\
nav a{margin-right:1.2em}p.note{color:#555;max-width:70em}\
table{border-collapse:collapse;font-size:13px;margin:.6em 0}\
td,th{border:1px solid #ccc;padding:3px 7px;vertical-align:top}th{background:#f1f3f6;text-align:left}\
td.num{text-align:right;font-variant-numeric:tabular-nums}\
td.met{color:#11761b;font-weight:600}td.missed{color:#b00020;font-weight:600}\
details.run{border:1px solid #ddd;border-radius:6px;margin:.5em 0;padding:.3em .8em}\
details.run>summary{cursor:pointer;font-size:15px;padding:.2em 0}\
details.run[open]>summary{border-bottom:1px solid #eee;margin-bottom:.5em}\
.figs{display:flex;flex-wrap:wrap;gap:1.5em;align-items:flex-start}\
.replay{border:1px solid #ddd;border-radius:4px;padding:.4em;display:inline-block}\
.replay canvas{display:block;touch-action:none;cursor:grab}\
.replay .controls{display:flex;gap:.6em;align-items:center;font-size:13px;margin-top:.3em}\
.replay input[type=range]{width:260px}\
img{max-width:100%;height:auto;display:block;border:1px solid #f0f0f0}\
.plot{position:relative;display:inline-block;max-width:100%;margin:1em 0}\
.plot .cursor{position:absolute;top:0;bottom:0;width:1px;background:rgba(200,0,0,.55);pointer-events:none}\
.gallery img{display:inline-block;width:49%;max-width:640px;margin:.2em 0}\
pre#selftest{display:none}body.only>*:not(.chosen){display:none}";

/// `s` with the characters HTML gives meaning to written as entities.
pub(crate) fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
