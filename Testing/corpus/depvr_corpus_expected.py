#!/usr/bin/python3
"""The independent reference for depvr's corpus test: what nibabel and pydicom read (never depvr).

Usage: depvr_corpus_expected.py OUT.json [--synth DIR]. Enumerates the test data Debian installs
(python3-nibabel, python3-pydicom, mricron-data; any may be absent) and writes a JSON record per
NIfTI/Analyze file, DICOM file and DICOM series (>= 2 files of one SeriesInstanceUID in a folder).
Geometry as ITK states it, in LPS: affine_lps = diag(-1,-1,1,1) @ nibabel's RAS affine (DICOM: from
ImagePositionPatient, ImageOrientationPatient, PixelSpacing); origin = affine_lps[:3,3]; spacing =
column norms; direction = normalised columns, as rows (column c = index axis c). Values: float64
after the file's scaling, frame 0 of a 4D file, indexed (x, y, z) = (i, j, k), DICOM (column, row,
slice); non-finite samples are the strings "nan", "inf", "-inf". status "image": nibabel/pydicom
load it, depvr must match or refuse in one line; "skip" (reason): they cannot, depvr must refuse.
--synth DIR writes an .img (voxel = index mod 251) beside copies of the header-only .hdr files and
of variants (analyze.hdr: funused1 scale, gl/cal scale, no origin; nifti1.hdr: no xform codes).
"""
import argparse, collections, glob, gzip, io, json, os, sys, warnings
import numpy as np
import nibabel as nib
import pydicom

NIBABEL = '/usr/lib/python3/dist-packages/nibabel'
PYDICOM = '/usr/lib/python3/dist-packages/pydicom/data'
MRICRON = '/usr/share/mricron/templates'
RAS_TO_LPS = np.diag([-1.0, -1.0, 1.0, 1.0])
KINDS = {'Nifti1Image': 'nifti1', 'Nifti1Pair': 'nifti1', 'Nifti2Image': 'nifti2', 'Nifti2Pair': 'nifti2',
         'Spm2AnalyzeImage': 'spm2', 'Spm99AnalyzeImage': 'spm99', 'AnalyzeImage': 'analyze'}


def num(x):
    x = float(x)
    return x if np.isfinite(x) else ('nan' if np.isnan(x) else ('inf' if x > 0 else '-inf'))


def geometry(affine_lps):
    """ITK's origin/spacing/direction of a 4x4 LPS voxel-to-world affine."""
    m = affine_lps[:3, :3]
    spacing = np.linalg.norm(m, axis=0)
    direction = m / np.where(spacing > 0, spacing, 1.0)
    cosines = np.abs(direction.T @ direction - np.eye(3))
    return {'affine_lps': [[num(v) for v in row] for row in affine_lps],
            'origin': [num(v) for v in affine_lps[:3, 3]], 'spacing': [num(v) for v in spacing],
            'direction': [[num(v) + 0.0 for v in row] for row in direction],
            'sheared': bool(cosines.max() > 1e-4)}


def sample_indices(shape):
    nx, ny, nz = shape[:3]
    idx = [(x, y, z) for z in (0, nz - 1) for y in (0, ny - 1) for x in (0, nx - 1)]
    idx += [(nx // 2, ny // 2, nz // 2), (nx // 3, ny // 2, (2 * nz) // 3)]
    return sorted(set(idx), key=idx.index)


def values(vol):
    """Statistics (in float64) and samples of a 3D array indexed [x, y, z]."""
    finite = vol.ravel() if vol.dtype.kind in 'iub' or np.isfinite(vol).all() else vol[np.isfinite(vol)]
    stats = [num(f(finite)) if finite.size else None for f in (np.min, np.max, lambda a: a.mean(dtype=np.float64))]
    return dict(zip(('min', 'max', 'mean'), stats), nan=int(np.isnan(vol).sum()) if finite.size < vol.size else 0,
                inf=int(np.isinf(vol).sum()) if finite.size < vol.size else 0,
                samples=[{'index': list(i), 'value': num(vol[i])} for i in sample_indices(vol.shape)])


# ----------------------------------------------------------------------------- NIfTI / Analyze
def raw_header(img):
    """The header as on disk: nibabel's img.header forgets scl_slope/scl_inter (the proxy keeps them)."""
    with nib.openers.ImageOpener(img.file_map.get('header', img.file_map['image']).filename) as f:
        return img.header_class.from_fileobj(f)


def nifti_record(path):
    rec = {'path': path, 'kind': 'nifti'}
    try:
        img = nib.load(path)
    except Exception as e:
        return dict(rec, status='skip', reason='nibabel cannot load it: %s' % e)
    rec['kind'] = KINDS.get(type(img).__name__, type(img).__name__)
    if rec['kind'] not in KINDS.values():
        return dict(rec, status='skip', reason='%s, not a NIfTI/Analyze volume' % type(img).__name__,
                    shape=list(img.shape))
    hdr = raw_header(img)
    shape = [int(n) for n in img.shape]
    rec.update(shape=shape, frames=shape[3] if len(shape) == 4 else 1, dtype=str(hdr.get_data_dtype()),
               endianness='big' if hdr.endianness == '>' else 'little', zooms=[num(z) for z in hdr.get_zooms()[:3]],
               slope_inter=[None if v is None else num(v) for v in (img.dataobj.slope, img.dataobj.inter)])
    rec.update(geometry(RAS_TO_LPS @ img.affine))
    if rec['kind'] in ('nifti1', 'nifti2'):
        sform, scode = hdr.get_sform(coded=True)
        qform, qcode = hdr.get_qform(coded=True)
        rec.update(sform_code=scode, qform_code=qcode, affine_from='sform' if scode else 'qform' if qcode else 'base',
                   scl_slope=num(hdr['scl_slope']), scl_inter=num(hdr['scl_inter']))
        if sform is not None and qform is not None:
            rec['sform_qform_max_difference'] = float(np.abs(sform - qform).max())
            rec['qform_lps'] = geometry(RAS_TO_LPS @ qform)
    else:  # nibabel reads any Analyze header as SPM2: origin field, funused1 scale, gl/cal fallback
        rec.update(affine_from='spm_origin' if np.any(hdr['origin'][:3]) else 'image_centre',
                   spm_origin=[int(v) for v in hdr['origin'][:3]], funused1=num(hdr['scl_slope']),
                   funused2=num(hdr['scl_inter']), glmin=int(hdr['glmin']), glmax=int(hdr['glmax']),
                   cal_min=num(hdr['cal_min']), cal_max=num(hdr['cal_max']))
    if len(shape) not in (3, 4):
        return dict(rec, status='skip', reason='nibabel loads it with %d dimensions, not 3 or 4' % len(shape))
    try:
        vol = np.asanyarray(img.dataobj[..., 0] if len(shape) == 4 else img.dataobj)  # scaled as nibabel does
    except Exception as e:
        return dict(rec, status='skip', reason='nibabel cannot read the voxels: %s' % e)
    return dict(rec, status='image', values=values(vol))


def synthesize(directory):
    """Pairs with data for the header-only .hdr files (voxel = index mod 251)."""
    os.makedirs(directory, exist_ok=True)
    made = []

    def write(name, hdr, block=None):  # block: the shipped header's bytes, kept as they are
        with open(os.path.join(directory, name + '.hdr'), 'wb') as f:
            f.write(block or hdr.binaryblock)
        data = (np.arange(int(np.prod(hdr.get_data_shape()))) % 251).reshape(hdr.get_data_shape(), order='F')
        with open(os.path.join(directory, name + '.img'), 'wb') as f:  # vox_offset counts in a pair's .img
            f.write(b'\0' * int(hdr.get_data_offset()) + data.astype(hdr.get_data_dtype()).tobytes(order='F'))
        made.append(os.path.join(directory, name + '.hdr'))

    variants = {'analyze': {'analyze_funused1': {'scl_slope': 0.5, 'scl_inter': 10.0},  # SPM2's funused1, funused2
                            'analyze_glcal': {'scl_slope': 0, 'glmin': 0, 'glmax': 250, 'cal_min': -1000, 'cal_max': -500},
                            'analyze_noorigin': {'origin': 0}},
                'nifti1': {'nifti1_nocodes': {'sform_code': 0, 'qform_code': 0}}}  # nibabel's base affine
    for name in ('nifti1', 'nifti2', 'analyze'):
        src = os.path.join(NIBABEL, 'tests/data', name + '.hdr')
        if os.path.exists(src):
            hdr = raw_header(nib.load(src))
            with open(src, 'rb') as f:
                write(name, hdr, f.read())
            for variant, fields in variants.get(name, {}).items():
                h = hdr.copy()
                for key, value in fields.items():
                    h[key] = value
                write(variant, h)
    return made


# ----------------------------------------------------------------------------- DICOM
def nframes(ds):
    n = str(ds.get('NumberOfFrames', 1) or 1)
    return int(n) if n.isdigit() else -1  # badVR.dcm says '1A'


def dicom_pixels(ds):
    """Pixel values (float64) after the modality LUT, [frame, row, col(, sample)]."""
    arr = ds.pixel_array
    if nframes(ds) == 1:
        arr = arr[np.newaxis]
    arr = pydicom.pixel_data_handlers.util.apply_modality_lut(arr, ds).astype(np.float64)
    if ds.get('Modality') == 'RTDOSE' and 'DoseGridScaling' in ds:
        arr = arr * float(ds.DoseGridScaling)
    return arr


def attr(ds, sequence, name, frame=0):
    """A float attribute of the image, else of an enhanced image's functional groups (frame's, then shared)."""
    groups = [g[min(frame, len(g) - 1)] for g in (ds.get('PerFrameFunctionalGroupsSequence'),
                                                  ds.get('SharedFunctionalGroupsSequence')) if g]
    for item in [ds] + [g[sequence].value[0] for g in groups if sequence in g and len(g[sequence].value)]:
        if name in item and item[name].value not in (None, ''):
            return np.array([float(v) for v in item[name].value])
    return None


def slice_frame(ds, frame=0):
    """LPS 4x4 of one slice (z column = unit normal, spacing filled in later), or None."""
    ipp = attr(ds, 'PlanePositionSequence', 'ImagePositionPatient', frame)
    iop = attr(ds, 'PlaneOrientationSequence', 'ImageOrientationPatient', frame)
    ps = attr(ds, 'PixelMeasuresSequence', 'PixelSpacing', frame)  # (between rows, between columns)
    if ipp is None or iop is None or ps is None:
        return None
    aff = np.eye(4)
    aff[:3, 0], aff[:3, 1], aff[:3, 2], aff[:3, 3] = iop[:3] * ps[1], iop[3:] * ps[0], np.cross(iop[:3], iop[3:]), ipp
    return aff


def dicom_common(ds):
    return {'modality': ds.get('Modality'), 'sop_class': str(ds.get('SOPClassUID', '')),
            'transfer_syntax': str(ds.file_meta.get('TransferSyntaxUID', '')) if 'file_meta' in ds.__dict__ else '',
            'photometric': ds.get('PhotometricInterpretation'), 'bits_allocated': ds.get('BitsAllocated'),
            'components': int(ds.get('SamplesPerPixel', 1)), 'pixel_spacing': [float(v) for v in ds.get('PixelSpacing', [])],
            'imager_pixel_spacing': [float(v) for v in ds.get('ImagerPixelSpacing', [])],
            'enhanced': 'PerFrameFunctionalGroupsSequence' in ds,  # geometry in the functional groups
            'rescale': [float(ds.get('RescaleSlope', 1) or 1), float(ds.get('RescaleIntercept', 0) or 0)],
            'dose_grid_scaling': float(ds.DoseGridScaling) if 'DoseGridScaling' in ds else None}


def dicom_record(path):
    rec = {'path': path, 'kind': 'dicom-single', 'gzip': path.endswith('.gz')}
    try:
        ds = pydicom.dcmread(io.BytesIO(gzip.open(path).read()) if rec['gzip'] else path)
    except Exception as e:
        return dict(rec, status='skip', reason='pydicom cannot parse it: %s' % e)
    if 'PixelData' not in ds:
        return dict(rec, status='skip', reason='no pixel data (%s)' % ds.get('SOPClassUID', 'no SOP class'))
    rec.update(dicom_common(ds))
    frames = max(nframes(ds), 1)
    rec.update(frames=frames, shape=[int(ds.get('Columns', 0)), int(ds.get('Rows', 0)), frames],
               mosaic='MOSAIC' in list(ds.get('ImageType', [])))
    aff = slice_frame(ds)
    offsets = [float(v) for v in ds.get('GridFrameOffsetVector', [])][:frames]  # RTDOSE: along the normal
    if aff is not None:
        if frames > 1 and rec['enhanced']:
            offsets = [float(slice_frame(ds, f)[:3, 3] @ aff[:3, 2]) for f in range(frames)]
        if frames > 1 and len(offsets) == frames:
            steps = np.diff(offsets)
            aff[:3, 2] *= steps.mean()
            rec['uneven_frames'] = bool(np.abs(steps - steps.mean()).max() > 1e-3 * abs(steps.mean()))
        rec.update(geometry(aff))
        if frames == 1:
            rec['spacing'][2] = None  # one slice: the z spacing is not stated by the image
    try:  # geometry above stands even when the pixels cannot be decoded
        arr = dicom_pixels(ds)
    except Exception as e:
        return dict(rec, status='skip', reason='pydicom cannot decode the pixels: %s' % str(e).split('\n')[0])
    vol = arr[..., 0] if arr.ndim == 4 else arr  # colour: the first sample, for the record only
    return dict(rec, status='image', values=values(np.transpose(vol, (2, 1, 0))))


def series_records(directory, paths):
    groups = {}
    for p in paths:
        try:
            ds = pydicom.dcmread(p)
        except Exception:
            continue
        if 'PixelData' in ds and 'SeriesInstanceUID' in ds:
            groups.setdefault(str(ds.SeriesInstanceUID), []).append((p, ds))
    out = []
    for uid, members in sorted(groups.items()):
        if len(members) < 2:
            continue
        rec = dict(dicom_common(members[0][1]), path=directory, kind='dicom-series', series_uid=uid,
                   files=sorted(os.path.basename(p) for p, _ in members))
        frames = [slice_frame(ds) for _, ds in members]
        sizes = {(int(ds.Rows), int(ds.Columns), nframes(ds)) for _, ds in members}
        problems = []
        if any(f is None for f in frames):
            problems.append('slices without position/orientation/spacing')
        elif len({tuple(np.round(f[:3, :3].ravel(), 4)) for f in frames}) > 1:
            problems.append('mixed orientations or pixel spacings')
        if len(sizes) > 1 or any(s[2] != 1 for s in sizes):
            problems.append('mixed sizes or multi-frame files')
        if not problems:
            normal = frames[0][:3, 2]
            order = sorted(range(len(members)), key=lambda i: float(frames[i][:3, 3] @ normal))
            pos = np.array([float(frames[i][:3, 3] @ normal) for i in order])
            steps = np.diff(pos)
            if np.any(np.abs(steps) < 1e-3):
                problems.append('duplicate slice positions')
            elif np.abs(steps - steps.mean()).max() > 1e-3 * steps.mean():
                problems.append('unevenly spaced slices (steps %s mm)' % sorted({round(s, 3) for s in steps}))
        if any('MOSAIC' in list(ds.get('ImageType', [])) for _, ds in members):
            problems.append('Siemens mosaics (each file tiles many slices)')
        if problems:
            out.append(dict(rec, status='skip', reason='not one regular volume: ' + '; '.join(problems)))
            continue
        try:
            vol = np.concatenate([dicom_pixels(members[i][1]) for i in order])
        except Exception as e:
            out.append(dict(rec, status='skip', reason='pydicom cannot decode the pixels: %s' % str(e).split('\n')[0]))
            continue
        aff = frames[order[0]] @ np.diag([1.0, 1.0, steps.mean(), 1.0])  # z column: the mean slice step
        rec.update(geometry(aff), files=[os.path.basename(members[i][0]) for i in order], frames=1,
                   shape=list(vol.shape[2:0:-1]) + [len(order)])
        out.append(dict(rec, status='image', values=values(np.transpose(vol, (2, 1, 0)))))
    return out


# ----------------------------------------------------------------------------- corpus
def corpus(synth_dir):
    nifti = sorted(set(glob.glob(NIBABEL + '/**/*.nii', recursive=True) + glob.glob(NIBABEL + '/**/*.nii.gz', recursive=True)
                       + glob.glob(NIBABEL + '/**/*.hdr', recursive=True) + glob.glob(MRICRON + '/*.nii.gz')))
    nifti += synthesize(synth_dir) if synth_dir else []
    dicom = [os.path.join(d, n) for root in (PYDICOM, NIBABEL) for d, _, names in os.walk(root) for n in names
             if n.endswith(('.dcm', '.dcm.gz')) or n == 'zipMR.gz' or ('.' not in n and 'test_files' in d)]
    return nifti, sorted(dicom)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('output')
    ap.add_argument('--synth', metavar='DIR', help='write .img files for the header-only pairs here')
    args = ap.parse_args()
    warnings.simplefilter('ignore')
    nifti, dicom = corpus(args.synth)
    records = [nifti_record(p) for p in nifti] + [dicom_record(p) for p in dicom]
    for d in sorted({os.path.dirname(p) for p in dicom}):  # GDCM, like depvr, sees no .gz
        records += series_records(d, [p for p in dicom if os.path.dirname(p) == d and not p.endswith('.gz')])
    doc = {'generator': 'Testing/corpus/depvr_corpus_expected.py',
           'versions': {'nibabel': nib.__version__, 'pydicom': pydicom.__version__, 'numpy': np.__version__},
           'roots': {'nibabel': NIBABEL, 'pydicom': PYDICOM, 'mricron': MRICRON}, 'records': records}
    with open(args.output, 'w') as f:
        json.dump(doc, f, indent=1, allow_nan=False)
    print('%s: %d records %s' % (args.output, len(records), dict(collections.Counter(r['status'] for r in records))))


if __name__ == '__main__':
    sys.exit(main())
