//! The FMI 2.0 co-simulation C functions (fmi2Functions.h), exported without a prefix as a
//! binary FMU's library does. Each one checks its pointers, runs inside `catch_unwind` (no panic
//! crosses the C ABI: a panic is logged and returned as fmi2Fatal) and translates to an
//! [`Instance`] call; every error goes through the importer's logger callback.

use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

use crate::instance::{Instance, Saved};

type Component = *mut c_void;
type Status = c_int;
type Boolean = c_int;

const OK: Status = 0;
const WARNING: Status = 1;
const DISCARD: Status = 2;
const ERROR: Status = 3;
const FATAL: Status = 4;

const CO_SIMULATION: c_int = 1;

/// fmi2CallbackLogger: printf-like, the message is a format string.
type Logger = Option<
    unsafe extern "C" fn(
        env: *mut c_void,
        instance_name: *const c_char,
        status: Status,
        category: *const c_char,
        message: *const c_char,
        ...
    ),
>;

/// fmi2CallbackFunctions.
#[repr(C)]
pub struct CallbackFunctions {
    logger: Logger,
    allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    step_finished: Option<unsafe extern "C" fn(*mut c_void, Status)>,
    component_environment: *mut c_void,
}

/// What the importer gave at instantiation, to log with.
struct Log {
    logger: Logger,
    env: *mut c_void,
    name: CString,
}

impl Log {
    fn message(&self, status: Status, text: &str) {
        let Some(logger) = self.logger else { return };
        let category = match status {
            OK => c"logAll",
            WARNING => c"logStatusWarning",
            _ => c"logStatusError",
        };
        // the message is a printf format: its own '%' doubled, no NUL inside
        let text = CString::new(text.replace('%', "%%").replace('\0', " ")).unwrap_or_default();
        // SAFETY: the importer's logger, called as fmi2Functions.h declares it, with valid
        // NUL-terminated strings that outlive the call.
        unsafe { logger(self.env, self.name.as_ptr(), status, category.as_ptr(), text.as_ptr()) };
    }
}

/// An instance as the importer holds it (fmi2Component).
struct Handle {
    log: Log,
    instance: Instance,
}

/// Runs `f`, turning a panic into fmi2Fatal (logged when `log` is known).
fn guarded(log: Option<&Log>, f: impl FnOnce() -> Status) -> Status {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(status) => status,
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown".to_string());
            if let Some(log) = log {
                log.message(FATAL, &format!("internal error (a bug in the trackride FMU): {what}"));
            }
            FATAL
        }
    }
}

/// Runs `f` on the instance behind `c` (fmi2Error for a NULL component); an `Err` is logged and
/// returned as fmi2Error.
fn with(c: Component, f: impl FnOnce(&mut Instance, &Log) -> Result<Status, String>) -> Status {
    if c.is_null() {
        return ERROR;
    }
    // SAFETY: a non-NULL component is one fmi2Instantiate returned and fmi2FreeInstance has not
    // freed (the FMI contract); calls on one instance are not concurrent.
    let comp = unsafe { &mut *(c as *mut Handle) };
    let log = &comp.log;
    let instance = &mut comp.instance;
    guarded(Some(log), || match f(instance, log) {
        Ok(status) => status,
        Err(message) => {
            log.message(ERROR, &message);
            ERROR
        }
    })
}

/// `n` elements at `p` (an empty slice for n = 0; an error for NULL with n > 0).
///
/// # Safety
/// `p` points to `n` valid elements when not NULL.
unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(format!("{what}: NULL array for {n} values"));
    }
    Ok(std::slice::from_raw_parts(p, n))
}

/// # Safety
/// `p` points to `n` writable elements when not NULL.
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(format!("{what}: NULL array for {n} values"));
    }
    Ok(std::slice::from_raw_parts_mut(p, n))
}

/// A C string, or `None` for NULL.
///
/// # Safety
/// `p` is NULL or a NUL-terminated string.
unsafe fn text(p: *const c_char) -> Option<String> {
    (!p.is_null()).then(|| CStr::from_ptr(p).to_string_lossy().into_owned())
}

/// The folder a `file:` URI names (fmuResourceLocation): `file:///a/b`, `file:/a/b` and
/// `file://localhost/a/b`, percent-escapes decoded; a plain path is taken as it is.
pub fn resource_dir(uri: &str) -> Result<PathBuf, String> {
    let path = if let Some(rest) = uri.strip_prefix("file://") {
        let rest = rest.strip_prefix("localhost").unwrap_or(rest);
        if !rest.starts_with('/') {
            return Err(format!("fmuResourceLocation '{uri}': only local file URIs are supported"));
        }
        rest.to_string()
    } else if let Some(rest) = uri.strip_prefix("file:") {
        rest.to_string()
    } else {
        uri.to_string()
    };
    let bytes = path.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            let hex =
                std::str::from_utf8(&bytes[i + 1..i + 3]).ok().and_then(|h| u8::from_str_radix(h, 16).ok());
            if let Some(b) = hex {
                out.push(b);
                i += 3;
                continue;
            }
        }
        out.push(bytes[i]);
        i += 1;
    }
    use std::os::unix::ffi::OsStringExt;
    Ok(PathBuf::from(std::ffi::OsString::from_vec(out)))
}

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// # Safety
/// FMI 2.0: the strings are NULL or NUL-terminated, `functions` NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: *const c_char,
    fmu_type: c_int,
    fmu_guid: *const c_char,
    fmu_resource_location: *const c_char,
    functions: *const CallbackFunctions,
    _visible: Boolean,
    _logging_on: Boolean,
) -> Component {
    let name = text(instance_name).unwrap_or_else(|| "trackride".to_string());
    let log = Log {
        logger: if functions.is_null() { None } else { (*functions).logger },
        env: if functions.is_null() { std::ptr::null_mut() } else { (*functions).component_environment },
        name: CString::new(name.replace('\0', " ")).unwrap_or_default(),
    };
    let guid = text(fmu_guid);
    let location = text(fmu_resource_location);
    let mut created: Component = std::ptr::null_mut();
    let status = guarded(Some(&log), || {
        let built = (|| {
            if fmu_type != CO_SIMULATION {
                return Err("this FMU is for co-simulation only (fmi2CoSimulation)".to_string());
            }
            let location = location.ok_or("fmuResourceLocation is NULL")?;
            let dir = resource_dir(&location)?;
            Instance::from_resources(&dir, guid.as_deref().unwrap_or(""))
        })();
        match built {
            Ok(instance) => {
                created = Box::into_raw(Box::new(Handle { log: clone_log(&log), instance })) as Component;
                OK
            }
            Err(message) => {
                log.message(ERROR, &format!("fmi2Instantiate: {message}"));
                ERROR
            }
        }
    });
    if status == OK {
        created
    } else {
        std::ptr::null_mut()
    }
}

fn clone_log(log: &Log) -> Log {
    Log { logger: log.logger, env: log.env, name: log.name.clone() }
}

/// # Safety
/// `c` is NULL or from fmi2Instantiate, not yet freed.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: Component) {
    if !c.is_null() {
        let _ = catch_unwind(|| drop(Box::from_raw(c as *mut Handle)));
    }
}

#[no_mangle]
pub extern "C" fn fmi2SetDebugLogging(
    c: Component,
    _logging_on: Boolean,
    _n_categories: usize,
    _categories: *const *const c_char,
) -> Status {
    // errors and warnings are always logged; there is nothing more to turn on
    with(c, |_, _| Ok(OK))
}

#[no_mangle]
pub extern "C" fn fmi2SetupExperiment(
    c: Component,
    _tolerance_defined: Boolean,
    _tolerance: f64,
    start_time: f64,
    _stop_time_defined: Boolean,
    _stop_time: f64,
) -> Status {
    with(c, |i, _| i.setup(start_time).map(|_| OK))
}

#[no_mangle]
pub extern "C" fn fmi2EnterInitializationMode(c: Component) -> Status {
    with(c, |_, _| Ok(OK))
}

#[no_mangle]
pub extern "C" fn fmi2ExitInitializationMode(c: Component) -> Status {
    with(c, |i, _| {
        i.start_stepping();
        Ok(OK)
    })
}

#[no_mangle]
pub extern "C" fn fmi2Terminate(c: Component) -> Status {
    with(c, |i, _| {
        i.terminate();
        Ok(OK)
    })
}

#[no_mangle]
pub extern "C" fn fmi2Reset(c: Component) -> Status {
    with(c, |i, _| i.reset().map(|_| OK))
}

/// # Safety
/// FMI 2.0: `vr` and `value` hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(c: Component, vr: *const c_uint, nvr: usize, value: *mut f64) -> Status {
    with(c, |i, _| {
        let vr = slice(vr, nvr, "fmi2GetReal")?;
        let value = slice_mut(value, nvr, "fmi2GetReal")?;
        for (r, v) in vr.iter().zip(value.iter_mut()) {
            *v = i.get_real(*r)?;
        }
        Ok(OK)
    })
}

/// # Safety
/// FMI 2.0: `vr` and `value` hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: Component,
    vr: *const c_uint,
    nvr: usize,
    value: *const f64,
) -> Status {
    with(c, |i, _| {
        let vr = slice(vr, nvr, "fmi2SetReal")?;
        let value = slice(value, nvr, "fmi2SetReal")?;
        for (r, v) in vr.iter().zip(value) {
            i.set_real(*r, *v)?;
        }
        Ok(OK)
    })
}

/// # Safety
/// FMI 2.0: `vr` and `value` hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: Component,
    vr: *const c_uint,
    nvr: usize,
    value: *mut Boolean,
) -> Status {
    with(c, |i, _| {
        let vr = slice(vr, nvr, "fmi2GetBoolean")?;
        let value = slice_mut(value, nvr, "fmi2GetBoolean")?;
        for (r, v) in vr.iter().zip(value.iter_mut()) {
            *v = i.get_boolean(*r)? as Boolean;
        }
        Ok(OK)
    })
}

/// # Safety
/// FMI 2.0: `vr` and `value` hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: Component,
    vr: *const c_uint,
    nvr: usize,
    value: *const Boolean,
) -> Status {
    with(c, |i, _| {
        let vr = slice(vr, nvr, "fmi2SetBoolean")?;
        let value = slice(value, nvr, "fmi2SetBoolean")?;
        for (r, v) in vr.iter().zip(value) {
            i.set_boolean(*r, *v != 0)?;
        }
        Ok(OK)
    })
}

/// No Integer or String variables: any reference is an error.
fn none_of(kind: &str, nvr: usize) -> Result<Status, String> {
    if nvr == 0 {
        Ok(OK)
    } else {
        Err(format!("this FMU has no {kind} variables"))
    }
}

#[no_mangle]
pub extern "C" fn fmi2GetInteger(c: Component, _vr: *const c_uint, nvr: usize, _value: *mut c_int) -> Status {
    with(c, |_, _| none_of("Integer", nvr))
}

#[no_mangle]
pub extern "C" fn fmi2SetInteger(
    c: Component,
    _vr: *const c_uint,
    nvr: usize,
    _value: *const c_int,
) -> Status {
    with(c, |_, _| none_of("Integer", nvr))
}

#[no_mangle]
pub extern "C" fn fmi2GetString(
    c: Component,
    _vr: *const c_uint,
    nvr: usize,
    _value: *mut *const c_char,
) -> Status {
    with(c, |_, _| none_of("String", nvr))
}

#[no_mangle]
pub extern "C" fn fmi2SetString(
    c: Component,
    _vr: *const c_uint,
    nvr: usize,
    _value: *const *const c_char,
) -> Status {
    with(c, |_, _| none_of("String", nvr))
}

/// # Safety
/// `state` is NULL or writable; `*state` NULL or from an earlier fmi2GetFMUstate.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: Component, state: *mut *mut c_void) -> Status {
    with(c, |i, _| {
        if state.is_null() {
            return Err("fmi2GetFMUstate: NULL state pointer".to_string());
        }
        let saved = i.save()?;
        if (*state).is_null() {
            *state = Box::into_raw(Box::new(saved)) as *mut c_void;
        } else {
            *(*state as *mut Saved) = saved;
        }
        Ok(OK)
    })
}

/// # Safety
/// `state` is NULL or from fmi2GetFMUstate, not yet freed.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: Component, state: *mut c_void) -> Status {
    with(c, |i, _| {
        if state.is_null() {
            return Err("fmi2SetFMUstate: NULL state".to_string());
        }
        i.restore(&*(state as *const Saved)).map(|_| OK)
    })
}

/// # Safety
/// `state` is NULL or writable; `*state` NULL or from fmi2GetFMUstate.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: Component, state: *mut *mut c_void) -> Status {
    with(c, |_, _| {
        if !state.is_null() && !(*state).is_null() {
            drop(Box::from_raw(*state as *mut Saved));
            *state = std::ptr::null_mut();
        }
        Ok(OK)
    })
}

fn not_serializable() -> Result<Status, String> {
    Err("this FMU cannot serialize its state (canSerializeFMUstate = false)".to_string())
}

#[no_mangle]
pub extern "C" fn fmi2SerializedFMUstateSize(c: Component, _state: *mut c_void, _size: *mut usize) -> Status {
    with(c, |_, _| not_serializable())
}

#[no_mangle]
pub extern "C" fn fmi2SerializeFMUstate(
    c: Component,
    _state: *mut c_void,
    _bytes: *mut c_char,
    _size: usize,
) -> Status {
    with(c, |_, _| not_serializable())
}

#[no_mangle]
pub extern "C" fn fmi2DeSerializeFMUstate(
    c: Component,
    _bytes: *const c_char,
    _size: usize,
    _state: *mut *mut c_void,
) -> Status {
    with(c, |_, _| not_serializable())
}

#[no_mangle]
pub extern "C" fn fmi2GetDirectionalDerivative(
    c: Component,
    _unknown: *const c_uint,
    _n_unknown: usize,
    _known: *const c_uint,
    _n_known: usize,
    _dv_known: *const f64,
    _dv_unknown: *mut f64,
) -> Status {
    with(c, |_, _| Err("this FMU provides no directional derivatives".to_string()))
}

#[no_mangle]
pub extern "C" fn fmi2SetRealInputDerivatives(
    c: Component,
    _vr: *const c_uint,
    _nvr: usize,
    _order: *const c_int,
    _value: *const f64,
) -> Status {
    with(c, |_, _| Err("this FMU does not interpolate inputs (canInterpolateInputs = false)".to_string()))
}

#[no_mangle]
pub extern "C" fn fmi2GetRealOutputDerivatives(
    c: Component,
    _vr: *const c_uint,
    _nvr: usize,
    _order: *const c_int,
    _value: *mut f64,
) -> Status {
    with(c, |_, _| Err("this FMU gives no output derivatives (maxOutputDerivativeOrder = 0)".to_string()))
}

#[no_mangle]
pub extern "C" fn fmi2DoStep(c: Component, current: f64, h: f64, _no_set_prior: Boolean) -> Status {
    with(c, |i, log| {
        let warnings = i.do_step(current, h)?;
        for w in &warnings {
            log.message(WARNING, w);
        }
        Ok(if warnings.is_empty() { OK } else { WARNING })
    })
}

#[no_mangle]
pub extern "C" fn fmi2CancelStep(c: Component) -> Status {
    with(c, |_, _| Err("fmi2CancelStep: steps are synchronous, there is nothing to cancel".to_string()))
}

/// The asynchronous-step status queries: steps are synchronous, so there is no status to give.
fn no_status() -> Result<Status, String> {
    Ok(DISCARD)
}

#[no_mangle]
pub extern "C" fn fmi2GetStatus(c: Component, _kind: c_int, _value: *mut Status) -> Status {
    with(c, |_, _| no_status())
}

#[no_mangle]
pub extern "C" fn fmi2GetRealStatus(c: Component, _kind: c_int, _value: *mut f64) -> Status {
    with(c, |_, _| no_status())
}

#[no_mangle]
pub extern "C" fn fmi2GetIntegerStatus(c: Component, _kind: c_int, _value: *mut c_int) -> Status {
    with(c, |_, _| no_status())
}

#[no_mangle]
pub extern "C" fn fmi2GetBooleanStatus(c: Component, _kind: c_int, _value: *mut Boolean) -> Status {
    with(c, |_, _| no_status())
}

#[no_mangle]
pub extern "C" fn fmi2GetStringStatus(c: Component, _kind: c_int, _value: *mut *const c_char) -> Status {
    with(c, |_, _| no_status())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resource_locations_as_importers_write_them() {
        assert_eq!(resource_dir("file:///tmp/a%20b/resources").unwrap(), PathBuf::from("/tmp/a b/resources"));
        assert_eq!(resource_dir("file:/tmp/x").unwrap(), PathBuf::from("/tmp/x"));
        assert_eq!(resource_dir("file://localhost/tmp/x").unwrap(), PathBuf::from("/tmp/x"));
        assert_eq!(resource_dir("/tmp/x").unwrap(), PathBuf::from("/tmp/x"));
        assert!(resource_dir("file://server/share").is_err());
        assert_eq!(resource_dir("file:///a%2").unwrap(), PathBuf::from("/a%2"));
    }

    #[test]
    fn a_bad_resource_location_gives_null_not_a_crash() {
        let c = unsafe {
            fmi2Instantiate(
                c"x".as_ptr(),
                CO_SIMULATION,
                c"{}".as_ptr(),
                c"file:///nonexistent".as_ptr(),
                std::ptr::null(),
                0,
                0,
            )
        };
        assert!(c.is_null());
        assert_eq!(fmi2DoStep(std::ptr::null_mut(), 0.0, 0.01, 0), ERROR);
    }
}
