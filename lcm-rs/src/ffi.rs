//! Declarations of the parts of `lcm/lcm.h` (LCM 1.3+) that the bindings use.
#![allow(non_camel_case_types)]

use std::os::raw::{c_char, c_int, c_uint, c_void};

#[repr(C)]
pub struct lcm_t {
    _opaque: [u8; 0],
}

#[repr(C)]
pub struct lcm_subscription_t {
    _opaque: [u8; 0],
}

#[repr(C)]
pub struct lcm_recv_buf_t {
    pub data: *mut c_void,
    pub data_size: u32,
    pub recv_utime: i64,
    pub lcm: *mut lcm_t,
}

pub type lcm_msg_handler_t = unsafe extern "C" fn(
    rbuf: *const lcm_recv_buf_t,
    channel: *const c_char,
    user_data: *mut c_void,
);

extern "C" {
    pub fn lcm_create(provider: *const c_char) -> *mut lcm_t;
    pub fn lcm_destroy(lcm: *mut lcm_t);
    pub fn lcm_get_fileno(lcm: *mut lcm_t) -> c_int;
    pub fn lcm_subscribe(
        lcm: *mut lcm_t,
        channel: *const c_char,
        handler: lcm_msg_handler_t,
        userdata: *mut c_void,
    ) -> *mut lcm_subscription_t;
    pub fn lcm_unsubscribe(lcm: *mut lcm_t, handler: *mut lcm_subscription_t) -> c_int;
    pub fn lcm_publish(
        lcm: *mut lcm_t,
        channel: *const c_char,
        data: *const c_void,
        datalen: c_uint,
    ) -> c_int;
    pub fn lcm_handle(lcm: *mut lcm_t) -> c_int;
    pub fn lcm_subscription_set_queue_capacity(
        handler: *mut lcm_subscription_t,
        num_messages: c_int,
    ) -> c_int;
}

/// `struct pollfd` of POSIX `poll`, used to wait for LCM's file descriptor without holding the
/// dispatch lock.
#[repr(C)]
pub struct PollFd {
    pub fd: c_int,
    pub events: std::os::raw::c_short,
    pub revents: std::os::raw::c_short,
}

pub const POLLIN: std::os::raw::c_short = 0x1;

extern "C" {
    pub fn poll(fds: *mut PollFd, nfds: std::os::raw::c_ulong, timeout: c_int) -> c_int;
}
